# A guided tour of the DIAG department map (thesis Fig. 3.3's building), for `make demo`.
# Room tags are points inside rooms, doors and objects as a user would give them (map frame, metres).
map: ../../shared/data/maps/thesis/dis-B1-2011-09-27.yaml
rooms:
  - {label: corridor_east, concept: Corridor, at: [18.67, 1.61]}
  - {label: corridor_middle, concept: Corridor, at: [14.22, 1.61]}
  - {label: north_wing, concept: Corridor, at: [2.47, 28.36]}
  - {label: west_office, concept: Office, at: [-3.18, 20.11]}
  - {label: south_lab, concept: Laboratory, at: [-2.68, -2.49]}
objects:
  - {label: fire_extinguisher1, concept: FireExtinguisher, pose: [14.22, 2.2], theta_deg: -90, size: [0.15, 0.6, 0.15], colour: red}
  - {label: cabinet1, concept: Cabinet, pose: [2.47, 28.9, 0.0], size: [1.0, 1.8, 0.5], colour: grey}
  - {label: recycle_bin1, concept: RecycleBin, pose: [18.67, 1.1, 1.5708], size: [0.38, 0.38], colour: blue}
robot: {pose: [14.0, 1.5, 0.0]}
