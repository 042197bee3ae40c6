# Real meshes nobody on this project made: the Gazebo models in ../shared/data/meshes and the
# downloads in ../shared/data/meshes/more (see their READMEs), given as mesh files with no parts
# and no YAML, units and up axes as published (centimetres, half-size game models, meshopt glTF). Their parts (cafe.counter_1,
# bus_stop.perch, stairs_120.step_1, ...) are discovered from the geometry; `interact scene info
# FILE` lists them. Where several parts would do (five counters, four steps, eight walls) a check
# names the one the prompt's parse picks. For developers: a user's clone lacks ../shared, so no
# test runs this suite.
# Run from the repository root:  interact evaluate --suite real --out /tmp/real
name: real
description: prompts on real furniture, room and vehicle meshes with discovered parts
defaults: {body: default, config: default, seed: 0, samples: 1}
prompts:
  # ---------------------------------------------------------------- a cafe table (68 faces, open boxes)
  - scene: ../shared/data/meshes/cafe_table.ply
    text: "standing at the table with both hands resting on its top"
    checks:
      - {check: relation, body_part: hands, object_part: cafe_table.top, within: 0.03}
      - {check: feet_on, part: floor.surface, within: 0.03}
      - {check: torso, orientation: vertical, tolerance: 35}
      - {check: non_collision, min: 0.98}
      - {check: not_floating}
  - scene: ../shared/data/meshes/cafe_table.ply
    text: "sitting on the table"
    checks:
      - {check: relation, body_part: buttocks, object_part: cafe_table.top, within: 0.03}
      - {check: pelvis_above, part: cafe_table.top, within_footprint: true}
      - {check: non_collision, min: 0.98}
      - {check: not_floating}
  # ---------------------------------------------------------------- a bus shelter with a perch bench
  - scene: ../shared/data/meshes/bus_stop.ply
    text: "sitting on the bench"
    checks:
      - {check: relation, body_part: buttocks, object_part: bus_stop.perch, within: 0.03}
      - {check: pelvis_above, part: bus_stop.perch, within_footprint: true}
      - {check: non_collision, min: 0.98}
      - {check: not_floating}
  - scene: ../shared/data/meshes/bus_stop.ply
    text: "perched on the bench with both feet on the ground"
    tags: [composition]
    checks:
      - {check: relation, body_part: buttocks, object_part: bus_stop.perch, within: 0.03}
      - {check: feet_on, part: floor.surface, within: 0.03}
      - {check: non_collision, min: 0.98}
      - {check: not_floating}
  # ---------------------------------------------------------------- a stair block, 0.2 m above z = 0
  - scene: ../shared/data/meshes/stairs_120.ply
    text: "standing on the stairs"
    checks:
      - {check: relation, body_part: soles, object_part: stairs_120.step_1, within: 0.03}
      - {check: torso, orientation: vertical, tolerance: 30}
      - {check: non_collision, min: 0.98}
      - {check: not_floating}
  - scene: ../shared/data/meshes/stairs_120.ply
    text: "sitting on the steps"
    checks:
      - {check: relation, body_part: buttocks, object_part: stairs_120.step_3, within: 0.03}
      - {check: relation, body_part: soles, object_part: stairs_120.step_1, within: 0.03}
      - {check: non_collision, min: 0.98}
      - {check: not_floating}
  # ---------------------------------------------------------------- a whole cafe (walls, bar, seats; floor at 0.19 m)
  - scene: ../shared/data/meshes/cafe.ply
    text: "hands on the bar counter"
    checks:
      - {check: relation, body_part: hands, object_part: cafe.counter_2, within: 0.03}
      - {check: feet_on, part: floor.surface, within: 0.03}
      - {check: non_collision, min: 0.98}
      - {check: not_floating}
  - scene: ../shared/data/meshes/cafe.ply
    text: "sitting up on the kitchen counter"
    checks:
      - {check: relation, body_part: buttocks, object_part: cafe.counter_1, within: 0.03}
      - {check: non_collision, min: 0.98}
      - {check: not_floating}
  - scene: ../shared/data/meshes/cafe.ply
    text: "lying on the floor"
    checks:
      - {check: relation, body_part: back, object_part: floor.surface, within: 0.03}
      - {check: torso, orientation: horizontal, tolerance: 30}
      - {check: penetration, max: 0.02}
      - {check: non_collision, min: 0.98}
  - scene: ../shared/data/meshes/cafe.ply
    text: "leaning against the wall"
    checks:
      - {check: relation, body_part: back, object_part: cafe.wall_1, within: 0.03}
      - {check: feet_on, part: floor.surface, within: 0.03}
      - {check: non_collision, min: 0.98}
  # ================================================================ more/: downloads as published
  # ---------------------------------------------------------------- an armchair (meshopt glTF, Y-up)
  - scene: ../shared/data/meshes/more/armchair_polyhaven_modern_arm_chair_01.glb
    text: "sitting in the armchair"
    checks:
      - {check: relation, body_part: buttocks, object_part: armchair_polyhaven_modern_arm_chair_01.seat, within: 0.03}
      - {check: pelvis_above, part: armchair_polyhaven_modern_arm_chair_01.seat, within_footprint: true}
      - {check: non_collision, min: 0.98}
      - {check: not_floating}
  - scene: ../shared/data/meshes/more/armchair_polyhaven_modern_arm_chair_01.glb
    text: "curled up in the round armchair"
    checks:
      - {check: relation, body_part: buttocks, object_part: armchair_polyhaven_modern_arm_chair_01.seat, within: 0.03}
      - {check: non_collision, min: 0.98}
      - {check: not_floating}
  # ---------------------------------------------------------------- a stool (glTF with a .bin)
  - scene: ../shared/data/meshes/more/stool_polyhaven_painted_wooden_stool/stool_polyhaven_painted_wooden_stool.gltf
    text: "sitting on the stool"
    checks:
      - {check: relation, body_part: buttocks, object_part: stool_polyhaven_painted_wooden_stool.seat, within: 0.03}
      - {check: feet_on, part: floor.surface, within: 0.03}
      - {check: non_collision, min: 0.98}
      - {check: not_floating}
  # ---------------------------------------------------------------- a three-seat sofa
  - scene: ../shared/data/meshes/more/sofa_polyhaven_sofa_03/sofa_polyhaven_sofa_03.gltf
    text: "sitting on the sofa"
    checks:
      - {check: relation, body_part: buttocks, object_part: sofa_polyhaven_sofa_03.seat, within: 0.03}
      - {check: pelvis_above, part: sofa_polyhaven_sofa_03.seat, within_footprint: true}
      - {check: non_collision, min: 0.98}
      - {check: not_floating}
  - scene: ../shared/data/meshes/more/sofa_polyhaven_sofa_03/sofa_polyhaven_sofa_03.gltf
    text: "lying on the couch"
    checks:
      - {check: relation, body_part: back, object_part: sofa_polyhaven_sofa_03.seat, within: 0.03}
      - {check: torso, orientation: horizontal, tolerance: 30}
      - {check: non_collision, min: 0.98}
  # ---------------------------------------------------------------- a double bed at half size (meshopt)
  - scene: ../shared/data/meshes/more/bed_kenney_bedDouble.glb
    text: "lying on the bed"
    checks:
      - {check: relation, body_part: back, object_part: bed_kenney_bedDouble.bed, within: 0.03}
      - {check: torso, orientation: horizontal, tolerance: 30}
      - {check: non_collision, min: 0.98}
  - scene: ../shared/data/meshes/more/bed_kenney_bedDouble.glb
    text: "sitting on the edge of the bed"
    checks:
      - {check: relation, body_part: buttocks, object_part: bed_kenney_bedDouble.bed, within: 0.03}
      - {check: feet_on, part: floor.surface, within: 0.03}
      - {check: non_collision, min: 0.98}
      - {check: not_floating}
  # ---------------------------------------------------------------- a dining table (meshopt)
  - scene: ../shared/data/meshes/more/dining_table_polyhaven_dining_table.glb
    text: "standing at the table with both hands on it"
    checks:
      - {check: relation, body_part: hands, object_part: dining_table_polyhaven_dining_table.top, within: 0.03}
      - {check: feet_on, part: floor.surface, within: 0.03}
      - {check: torso, orientation: vertical, tolerance: 35}
      - {check: non_collision, min: 0.98}
  # ---------------------------------------------------------------- a wooden table, 0.80 m
  - scene: ../shared/data/meshes/more/table_polyhaven_wooden_table_02/table_polyhaven_wooden_table_02.gltf
    text: "sitting on the table"
    checks:
      - {check: relation, body_part: buttocks, object_part: table_polyhaven_wooden_table_02.top, within: 0.03}
      - {check: pelvis_above, part: table_polyhaven_wooden_table_02.top, within_footprint: true}
      - {check: non_collision, min: 0.98}
      - {check: not_floating}
  # ---------------------------------------------------------------- a study desk in centimetres, Y-up STL
  - scene: ../shared/data/meshes/more/desk_furniture_sim_studyTable_Main.stl
    text: "standing at the desk with both hands on the desk"
    checks:
      - {check: relation, body_part: hands, object_part: desk_furniture_sim_studyTable_Main.top, within: 0.03}
      - {check: feet_on, part: floor.surface, within: 0.03}
      - {check: non_collision, min: 0.98}
  # ---------------------------------------------------------------- a toilet at half size (meshopt)
  - scene: ../shared/data/meshes/more/toilet_kenney_toilet.glb
    text: "sitting on the toilet"
    checks:
      - {check: relation, body_part: buttocks, object_part: toilet_kenney_toilet.seat, within: 0.03}
      - {check: feet_on, part: floor.surface, within: 0.03}
      - {check: non_collision, min: 0.98}
      - {check: not_floating}
  # ---------------------------------------------------------------- a kitchen base cabinet, Z-up as its README says
  - scene: ../shared/data/meshes/more/kitchen_cabinet_furniture_sim_cabinetbase.stl
    placement: {up: z}
    text: "standing with both hands on the cabinet"
    checks:
      - {check: relation, body_part: hands, object_part: kitchen_cabinet_furniture_sim_cabinetbase.mesh, within: 0.03}
      - {check: feet_on, part: floor.surface, within: 0.03}
      - {check: non_collision, min: 0.98}
  # ---------------------------------------------------------------- a room shell (walls, floor, ceiling, door)
  - scene: ../shared/data/meshes/more/room_drake_living_room/room_drake_living_room.gltf
    text: "leaning against the wall"
    checks:
      - {check: relation, body_part: back, object_part: room_drake_living_room.wall_1, within: 0.03}
      - {check: feet_on, part: floor.surface, within: 0.03}
      - {check: non_collision, min: 0.98}
  - scene: ../shared/data/meshes/more/room_drake_living_room/room_drake_living_room.gltf
    text: "lying on the floor"
    checks:
      - {check: relation, body_part: back, object_part: floor.surface, within: 0.03}
      - {check: torso, orientation: horizontal, tolerance: 30}
      - {check: non_collision, min: 0.98}
  # ---------------------------------------------------------------- a toy-scale pickup truck and a motorcycle
  - scene: ../shared/data/meshes/more/car_kenney_vehicle_truck_red/car_kenney_vehicle_truck_red.glb
    text: "leaning against the truck"
    checks:
      - {check: relation, body_part: hands, object_part: car_kenney_vehicle_truck_red.bed, within: 0.03}
      - {check: feet_on, part: floor.surface, within: 0.03}
      - {check: non_collision, min: 0.98}
  - scene: ../shared/data/meshes/more/motorcycle_kenney_vehicle_motorcycle/motorcycle_kenney_vehicle_motorcycle.glb
    text: "sitting on the motorcycle"
    checks:
      - {check: relation, body_part: buttocks, object_part: motorcycle_kenney_vehicle_motorcycle.top, within: 0.03}
      - {check: non_collision, min: 0.98}
      - {check: not_floating}
