name: box_90mm
mesh: box_90mm.obj
mass: 0.3
friction: 0.5
restitution: 0.0
color: [0.9, 0.5, 0.2]
collision: convex_hull
tags: [box]
