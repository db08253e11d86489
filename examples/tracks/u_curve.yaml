# The seed paper's U-curve (Bertolazzi, Biral, Da Lio; method.md section 8): a 50 m straight, a half
# circle of radius 50 m turning left, a 50 m straight. Half-widths 1.85 m as in one public version of
# it (docs/design notes, vehicles.md). The curvature jumps from 0 to 0.02 1/m and back, as in the
# paper: road tables ramp each jump over RoadTableOptions::jump_ramp (0.5 m by default).
# Geometry: starts at (0, 0) heading east, the arc ends at (50, 100) heading west, the road ends at
# (0, 100); length 100 + 50 pi = 257.0796 m.
name: u_curve
closed: false
start: {x: 0, y: 0, heading: 0}
width: {left: 1.85, right: 1.85}
segments:
  - straight: 50
  - arc: {radius: 50, angle: 180, direction: left}
  - straight: 50
