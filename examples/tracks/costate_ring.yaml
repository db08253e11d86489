# costate ring: the project's own default circuit (embedded in the library; README main job, tests).
# Anticlockwise, about 3.6 km, 12 m wide (15 m on the pit straight), curvature continuous everywhere
# (every corner is clothoid - arc - clothoid), with a mix of corners:
#   T1      left 90 deg, R 45 m, after the pit straight: the heavy braking zone
#   T2      right 45 deg, R 60 m
#   T3      fast sweeper left 90 deg, R 200 m
#   T4-T5   chicane right-left, R 35 m, with a 30 m curvature reversal
#   T6      left 45 deg, R 90 m, onto the long back straight (800 m)
#   T7      hairpin left 180 deg, R 16 m
#   T8      fast right 90 deg, R 120 m
#   T9-T10  flat-out kink right-left, R 400 m
#   T11     last corner left 90 deg, R 70 m, onto the pit straight
# Corner angles above include the clothoids' share (length / 2R each); the arc angles below are
# what is left. Closure at load time (segment_track.hpp): the angle of T11's arc is set so that the
# heading turns by exactly 360 deg, then the pit straight and the south straight (perpendicular to
# each other) get the lengths that make the end meet the start; the load notes report the values.
# Coordinates: x east, y north (m); the start line is at (0, 0) heading east.
name: costate_ring
closed: true
start: {x: 0, y: 0, heading: 0}
width: {left: 6.0, right: 6.0}
closure: {heading: t11, position: [pit, south], tolerance: 0.01}
segments:
  - straight: {length: 526, id: pit, width: {left: 7.5, right: 7.5}}
  # T1
  - clothoid: {length: 25, to_width: {left: 6.0, right: 6.0}}
  - arc: {radius: 45, angle: 58, direction: left}
  - clothoid: 25
  - straight: 60
  # T2
  - clothoid: 20
  - arc: {radius: 60, angle: 26, direction: right}
  - clothoid: 20
  - straight: 100
  # T3
  - clothoid: 60
  - arc: {radius: 200, angle: 73, direction: left}
  - clothoid: 60
  - straight: 150
  # T4-T5
  - clothoid: 15
  - arc: {radius: 35, angle: 30, direction: right}
  - clothoid: 30
  - arc: {radius: 35, angle: 30, direction: left}
  - clothoid: 15
  - straight: 60
  # T6
  - clothoid: 30
  - arc: {radius: 90, angle: 26, direction: left}
  - clothoid: 30
  - straight: {length: 800, id: back}
  # T7
  - clothoid: 12
  - arc: {radius: 16, angle: 137, direction: left}
  - clothoid: 12
  - straight: 60
  # T8
  - clothoid: 60
  - arc: {radius: 120, angle: 61, direction: right}
  - clothoid: 60
  - straight: {length: 195, id: south}
  # T9-T10
  - clothoid: 40
  - arc: {radius: 400, angle: 5, direction: right}
  - clothoid: 80
  - arc: {radius: 400, angle: 5, direction: left}
  - clothoid: 40
  - straight: 150
  # T11
  - clothoid: 40
  - arc: {radius: 70, angle: 56.9, direction: left, id: t11}
  - clothoid: 40
  - straight: {length: 100, to_width: {left: 7.5, right: 7.5}}
