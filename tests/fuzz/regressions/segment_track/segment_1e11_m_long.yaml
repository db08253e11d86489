# costate rinart li0, 0) heading east.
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
  #straight: 60
  # T6
  - clothoid: 30
  - arc: {radius: 90, angle: 26, direction: left}
  - clothoid: 30
  - straight: {length: 800, id: back}
  # T7
  - clothoid: 12
  - arc: {radius: 16, angle: 137, direction: left}
  - clothoid: 121111111111
  - straight: 60
  # T8
  - clothoid: 17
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
