name: cube_1kg
mesh: cube_50mm.obj
mass: 1.0
friction: 0.5
restitution: 0.0
color: [0.2, 0.6, 0.9]
collision: convex_hull
tags: [box, fits]
