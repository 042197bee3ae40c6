# Real meshes nobody on this project made (issue 13): the Gazebo models in ../shared/data/meshes
# (see its README), given as mesh files with no parts and no YAML. Their parts (cafe.counter_1,
# bus_stop.perch, stairs_120.step_1, ...) are discovered from the geometry; `interact scene info
# FILE` lists them. Where several parts would do (five counters, four steps, eight walls) a check
# names the one the prompt's parse picks. For developers: a user's clone lacks ../shared, so no
# test runs this suite.
# Run from the repository root:  interact evaluate --suite real --out /tmp/real
name: real
description: prompts on real furniture and room meshes with discovered parts (issue 13)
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
