# A 1.5 m wide corridor looping around a 12 m x 8 m block: long runs where
# odometry drift shows and a loop to close. Bits of furniture along the walls
# give the scan matcher features.
# Format: see minor/src/minor/sim/world.py (metres, radians, REP-103).
# Ground-truth map: corridor_loop_map.pgm + corridor_loop_map.yaml, generated
# by scripts/make_world_maps (do not edit them by hand).
name: corridor_loop
description: 1.5 m wide rectangular loop corridor around a 12 m x 8 m block.
frame: world
resolution: 0.05
start: [-4.0, -4.75, 0.0]
walls:
  - closed: true      # outer wall
    points: [[-7.5, -5.5], [7.5, -5.5], [7.5, 5.5], [-7.5, 5.5]]
  - closed: true      # the block
    points: [[-6.0, -4.0], [6.0, -4.0], [6.0, 4.0], [-6.0, 4.0]]
boxes:
  # South corridor (y in -5.5..-4)
  - {centre: [-2.0, -5.35], size: [0.6, 0.3]}
  - {centre: [1.5, -4.15], size: [0.8, 0.3]}
  - {centre: [4.5, -5.3], size: [0.4, 0.4]}
  # East corridor (x in 6..7.5)
  - {centre: [7.35, -1.5], size: [0.3, 0.8]}
  - {centre: [6.15, 1.0], size: [0.3, 0.5]}
  - {centre: [7.3, 3.0], size: [0.4, 0.4], yaw: 0.6}
  # North corridor (y in 4..5.5)
  - {centre: [3.0, 5.35], size: [0.9, 0.3]}
  - {centre: [0.0, 4.15], size: [0.6, 0.3]}
  - {centre: [-3.5, 5.3], size: [0.5, 0.4]}
  # West corridor (x in -7.5..-6)
  - {centre: [-7.35, 2.0], size: [0.3, 1.0]}
  - {centre: [-6.15, -1.0], size: [0.3, 0.6]}
pillars:
  - {centre: [5.5, -5.3], radius: 0.1}
  - {centre: [-5.0, 5.3], radius: 0.1}
  - {centre: [6.2, -2.8], radius: 0.12}
  - {centre: [-7.3, -3.0], radius: 0.12}
# The corridor's centre line, counter-clockwise; route[0] is just ahead of
# the start so that a loop ends where it began.
route:
  - [-3.0, -4.75]
  - [6.75, -4.75]
  - [6.75, 4.75]
  - [-6.75, 4.75]
  - [-6.75, -4.75]
