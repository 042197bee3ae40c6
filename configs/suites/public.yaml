# The public prompt suite: prompts over the built-in scenes, each with geometric checks
# the result must satisfy. Checks never look at a score; their vocabulary is in README.md here.
# Tags: `issue` (the prompts the suite began with), `composition` (several clauses), `paraphrase` (another wording
# of a prompt above).
name: public
description: public prompt suite over the built-in scenes
defaults: {body: default, config: default, seed: 0, samples: 1}
prompts:
  # ---------------------------------------------------------------- piano_room
  - scene: piano_room
    text: "sitting and playing piano, hands on piano keys, feet flat on the ground"
    tags: [issue, composition]
    checks:
      - {check: relation, body_part: buttocks, object_part: bench.seat, within: 0.03}
      - {check: pelvis_above, part: bench.seat, within_footprint: true}
      - {check: joint_angle, joint: [left_knee, right_knee], min: 60, max: 130}
      - {check: near, joints: [left_index3, right_index3], part: piano.keys, within: 0.03}
      - {check: feet_on, part: floor.surface, within: 0.03}
      - {check: torso, orientation: vertical, tolerance: 30}
      - {check: non_collision, min: 0.98}
      - {check: not_floating}
  - scene: piano_room
    text: "playing the piano"
    tags: [paraphrase]
    checks:
      - {check: relation, body_part: buttocks, object_part: bench.seat, within: 0.03}
      - {check: pelvis_above, part: bench.seat, within_footprint: true}
      - {check: near, joints: [left_index3, right_index3], part: piano.keys, within: 0.03}
      - {check: torso, orientation: vertical, tolerance: 30}
      - {check: non_collision, min: 0.98}
      - {check: not_floating}
  - scene: piano_room
    text: "a person seated on the piano bench with fingers on the keyboard"
    tags: [paraphrase, composition]
    checks:
      - {check: relation, body_part: buttocks, object_part: bench.seat, within: 0.03}
      - {check: pelvis_above, part: bench.seat, within_footprint: true}
      - {check: near, joints: [left_index3, right_index3], part: piano.keys, within: 0.03}
      - {check: torso, orientation: vertical, tolerance: 30}
      - {check: non_collision, min: 0.98}
      - {check: not_floating}
  - scene: piano_room
    text: "sitting at the piano with the right foot on the pedal"
    tags: [composition]
    checks:
      - {check: relation, body_part: buttocks, object_part: bench.seat, within: 0.03}
      - {check: pelvis_above, part: bench.seat, within_footprint: true}
      - {check: relation, body_part: right_sole, object_part: piano.pedals, within: 0.03}
      - {check: torso, orientation: vertical, tolerance: 30}
      - {check: non_collision, min: 0.98}
      - {check: not_floating}
  # ---------------------------------------------------------------- bench
  - scene: bench
    text: "sitting on the bench"
    tags: [issue]
    checks:
      - {check: relation, body_part: buttocks, object_part: bench.seat, within: 0.03}
      - {check: pelvis_above, part: bench.seat, within_footprint: true}
      - {check: joint_angle, joint: [left_knee, right_knee], min: 60, max: 130}
      - {check: joint_angle, joint: [left_hip, right_hip], min: 60, max: 130}
      - {check: feet_on, part: floor.surface, within: 0.05}
      - {check: torso, orientation: vertical, tolerance: 30}
      - {check: non_collision, min: 0.98}
      - {check: not_floating}
  - scene: bench
    text: "sitting on the bench, leaning back against the backrest"
    tags: [composition]
    checks:
      - {check: relation, body_part: buttocks, object_part: bench.seat, within: 0.03}
      - {check: relation, body_part: back, object_part: bench.backrest, within: 0.03}
      - {check: pelvis_above, part: bench.seat, within_footprint: true}
      - {check: joint_angle, joint: [left_knee, right_knee], min: 60, max: 140}
      - {check: torso, orientation: vertical, tolerance: 40}
      - {check: non_collision, min: 0.98}
      - {check: not_floating}
  - scene: bench
    text: "lying on the bench"
    checks:
      - {check: relation, body_part: back, object_part: bench.seat, within: 0.03}
      - {check: pelvis_above, part: bench.seat, within_footprint: true}
      - {check: torso, orientation: horizontal, tolerance: 20, facing: up}
      - {check: non_collision, min: 0.98}
      - {check: not_floating}
  - scene: bench
    text: "standing on the bench"
    checks:
      - {check: feet_on, part: bench.seat, within: 0.03}
      - {check: pelvis_above, part: bench.seat, within_footprint: true}
      - {check: joint_angle, joint: [left_knee, right_knee], min: 150}
      - {check: torso, orientation: vertical, tolerance: 20}
      - {check: non_collision, min: 0.98}
      - {check: not_floating}
  # ---------------------------------------------------------------- bike
  - scene: bike
    text: "riding the bike"
    checks:
      - {check: relation, body_part: buttocks, object_part: bike.saddle, within: 0.03}
      - {check: pelvis_above, part: bike.saddle, within_footprint: true, margin: 0.05}
      - {check: relation, body_part: left_hand, object_part: bike.left_grip, within: 0.03}
      - {check: relation, body_part: right_hand, object_part: bike.right_grip, within: 0.03}
      - {check: relation, body_part: left_sole, object_part: bike.left_pedal, within: 0.03}
      - {check: relation, body_part: right_sole, object_part: bike.right_pedal, within: 0.03}
      - {check: torso, orientation: vertical, tolerance: 50}
      - {check: non_collision, min: 0.98}
      - {check: not_floating}
  - scene: bike
    text: "cycling, hands on the handlebar"
    tags: [paraphrase, composition]
    checks:
      - {check: relation, body_part: buttocks, object_part: bike.saddle, within: 0.03}
      - {check: relation, body_part: hands, object_part: bike.handlebar, within: 0.03}
      - {check: relation, body_part: [left_sole, right_sole], object_part: bike.left_pedal, any: true, within: 0.05}
      - {check: relation, body_part: [left_sole, right_sole], object_part: bike.right_pedal, any: true, within: 0.05}
      - {check: non_collision, min: 0.98}
      - {check: not_floating}
  - scene: bike
    text: "standing next to the bike holding the handlebar"
    tags: [composition]
    checks:
      - {check: relation, body_part: left_hand, object_part: bike.left_grip, within: 0.03}
      - {check: relation, body_part: right_hand, object_part: bike.right_grip, within: 0.03}
      - {check: feet_on, part: floor.surface, within: 0.03}
      - {check: joint_angle, joint: [left_knee, right_knee], min: 140}
      - {check: torso, orientation: vertical, tolerance: 30}
      - {check: non_collision, min: 0.98}
      - {check: not_floating}
  # ---------------------------------------------------------------- recumbent_bike
  - scene: recumbent_bike
    text: "riding a recumbent bike, sitting"
    tags: [issue, composition]
    checks:
      - {check: relation, body_part: buttocks, object_part: bike.seat, within: 0.03}
      - {check: relation, body_part: back, object_part: bike.backrest, within: 0.03}
      - {check: pelvis_above, part: bike.seat, within_footprint: true}
      - {check: relation, body_part: left_hand, object_part: bike.left_handle, within: 0.03}
      - {check: relation, body_part: right_hand, object_part: bike.right_handle, within: 0.03}
      - {check: relation, body_part: left_sole, object_part: bike.left_pedal, within: 0.03}
      - {check: relation, body_part: right_sole, object_part: bike.right_pedal, within: 0.03}
      - {check: non_collision, min: 0.98}
      - {check: not_floating}
  - scene: recumbent_bike
    text: "pedalling the exercise bike"
    tags: [paraphrase]
    checks:
      - {check: relation, body_part: buttocks, object_part: bike.seat, within: 0.03}
      - {check: relation, body_part: back, object_part: bike.backrest, within: 0.03}
      - {check: relation, body_part: left_sole, object_part: bike.left_pedal, within: 0.03}
      - {check: relation, body_part: right_sole, object_part: bike.right_pedal, within: 0.03}
      - {check: non_collision, min: 0.98}
      - {check: not_floating}
  # ---------------------------------------------------------------- boat
  - scene: boat
    text: "sitting and paddling a wooden boat, spreading arms"
    tags: [issue, composition]
    checks:
      - {check: relation, body_part: buttocks, object_part: boat.seat, within: 0.03}
      - {check: pelvis_above, part: boat.seat, within_footprint: true}
      - {check: relation, body_part: left_hand, object_part: boat.shaft, within: 0.03}
      - {check: relation, body_part: right_hand, object_part: boat.shaft, within: 0.03}
      - {check: distance, joints: [left_wrist, right_wrist], min: 0.8}
      - {check: torso, orientation: vertical, tolerance: 30}
      - {check: non_collision, min: 0.98}
      - {check: not_floating}
  - scene: boat
    text: "sitting in the boat"
    checks:
      - {check: relation, body_part: buttocks, object_part: boat.seat, within: 0.03}
      - {check: pelvis_above, part: boat.seat, within_footprint: true}
      - {check: torso, orientation: vertical, tolerance: 30}
      - {check: non_collision, min: 0.98}
      - {check: not_floating}
  - scene: boat
    text: "rowing the canoe with both hands on the paddle"
    tags: [paraphrase, composition]
    checks:
      - {check: relation, body_part: buttocks, object_part: boat.seat, within: 0.03}
      - {check: relation, body_part: hands, object_part: boat.shaft, within: 0.03}
      - {check: torso, orientation: vertical, tolerance: 30}
      - {check: non_collision, min: 0.98}
      - {check: not_floating}
  # ---------------------------------------------------------------- bridge
  - scene: bridge
    text: "walking on a bridge"
    tags: [issue]
    checks:
      - {check: feet_on, part: bridge.deck, within: 0.03, any: true}
      - {check: feet_on, part: bridge.deck, within: 0.10}
      - {check: pelvis_above, part: bridge.deck, within_footprint: true}
      - {check: distance, joints: [left_ankle, right_ankle], min: 0.25}
      - {check: torso, orientation: vertical, tolerance: 20}
      - {check: non_collision, min: 0.98}
      - {check: not_floating}
  - scene: bridge
    text: "standing on the bridge holding the railing with the right hand"
    tags: [composition]
    checks:
      - {check: feet_on, part: bridge.deck, within: 0.03}
      - {check: relation, body_part: right_hand, object_part: bridge.right_railing, within: 0.03}
      - {check: torso, orientation: vertical, tolerance: 25}
      - {check: non_collision, min: 0.98}
      - {check: not_floating}
  - scene: bridge
    text: "leaning on the railing of the bridge"
    checks:
      - {check: feet_on, part: bridge.deck, within: 0.03}
      - {check: relation, body_part: hands, object_part: bridge.right_railing, within: 0.03}
      - {check: non_collision, min: 0.98}
      - {check: not_floating}
  # ---------------------------------------------------------------- bedroom
  - scene: bedroom
    text: "lying on the bed"
    tags: [issue]
    checks:
      - {check: relation, body_part: back, object_part: bed.mattress, within: 0.03}
      - {check: relation, body_part: head, object_part: bed.pillow, within: 0.03}
      - {check: pelvis_above, part: bed.mattress, within_footprint: true}
      - {check: torso, orientation: horizontal, tolerance: 20, facing: up}
      - {check: non_collision, min: 0.98}
      - {check: not_floating}
  - scene: bedroom
    text: "sitting on the edge of the bed"
    checks:
      - {check: relation, body_part: buttocks, object_part: bed.mattress, within: 0.03}
      - {check: pelvis_above, part: bed.mattress, within_footprint: true}
      - {check: joint_angle, joint: [left_knee, right_knee], min: 60, max: 130}
      - {check: feet_on, part: floor.surface, within: 0.05}
      - {check: torso, orientation: vertical, tolerance: 30}
      - {check: non_collision, min: 0.98}
      - {check: not_floating}
  - scene: bedroom
    text: "lying face down on the bed"
    checks:
      - {check: relation, body_part: belly, object_part: bed.mattress, within: 0.03}
      - {check: pelvis_above, part: bed.mattress, within_footprint: true}
      - {check: torso, orientation: horizontal, tolerance: 20, facing: down}
      - {check: non_collision, min: 0.98}
      - {check: not_floating}
  - scene: bedroom
    text: "leaning against the wall"
    checks:
      - {check: relation, body_part: back, object_part: wall.surface, within: 0.03}
      - {check: feet_on, part: floor.surface, within: 0.03}
      - {check: torso, orientation: vertical, tolerance: 30}
      - {check: non_collision, min: 0.98}
      - {check: not_floating}
  # ---------------------------------------------------------------- living_room
  - scene: living_room
    text: "sitting on the sofa"
    checks:
      - {check: relation, body_part: buttocks, object_part: sofa.seat, within: 0.03}
      - {check: pelvis_above, part: sofa.seat, within_footprint: true}
      - {check: joint_angle, joint: [left_knee, right_knee], min: 60, max: 130}
      - {check: feet_on, part: floor.surface, within: 0.05}
      - {check: torso, orientation: vertical, tolerance: 35}
      - {check: non_collision, min: 0.98}
      - {check: not_floating}
  - scene: living_room
    text: "sitting on the couch with the right arm on the armrest"
    tags: [paraphrase, composition]
    checks:
      - {check: relation, body_part: buttocks, object_part: sofa.seat, within: 0.03}
      - {check: relation, body_part: right_forearm, object_part: sofa.right_armrest, within: 0.03}
      - {check: pelvis_above, part: sofa.seat, within_footprint: true}
      - {check: non_collision, min: 0.98}
      - {check: not_floating}
  - scene: living_room
    text: "lying on the sofa"
    checks:
      - {check: relation, body_part: back, object_part: sofa.seat, within: 0.03}
      - {check: pelvis_above, part: sofa.seat, within_footprint: true}
      - {check: torso, orientation: horizontal, tolerance: 25, facing: up}
      - {check: non_collision, min: 0.98}
      - {check: not_floating}
  - scene: living_room
    text: "leaning on the coffee table with both hands"
    tags: [composition]
    checks:
      - {check: relation, body_part: hands, object_part: table.top, within: 0.03}
      - {check: feet_on, part: floor.surface, within: 0.03}
      - {check: non_collision, min: 0.98}
      - {check: not_floating}
  # ---------------------------------------------------------------- empty_room (pose prompts)
  - scene: empty_room
    text: "raising both hands above the head"
    tags: [issue]
    checks:
      - {check: height, joint: [left_wrist, right_wrist], above_joint: head, by: 0.05}
      - {check: feet_on, part: floor.surface, within: 0.03}
      - {check: torso, orientation: vertical, tolerance: 20}
      - {check: non_collision, min: 0.98}
      - {check: not_floating}
  - scene: empty_room
    text: "squatting"
    tags: [issue]
    checks:
      - {check: feet_on, part: floor.surface, within: 0.03}
      - {check: joint_angle, joint: [left_knee, right_knee], max: 100}
      - {check: joint_angle, joint: [left_hip, right_hip], max: 110}
      - {check: height, joint: pelvis, max: 0.6}
      - {check: non_collision, min: 0.98}
      - {check: not_floating}
  - scene: empty_room
    text: "kneeling on one knee"
    tags: [issue]
    checks:
      - {check: relation, body_part: [left_knee, right_knee], object_part: floor.surface, any: true, within: 0.03}
      - {check: relation, body_part: [left_sole, right_sole], object_part: floor.surface, any: true, within: 0.03}
      - {check: joint_angle, joint: [left_knee, right_knee], min: 60, max: 120}
      - {check: height, joint: pelvis, max: 0.75}
      - {check: torso, orientation: vertical, tolerance: 30}
      - {check: non_collision, min: 0.98}
      - {check: not_floating}
  - scene: empty_room
    text: "standing with arms spread wide"
    tags: [composition]
    checks:
      - {check: feet_on, part: floor.surface, within: 0.03}
      - {check: distance, joints: [left_wrist, right_wrist], min: 1.2}
      - {check: joint_angle, joint: [left_knee, right_knee], min: 150}
      - {check: torso, orientation: vertical, tolerance: 20}
      - {check: non_collision, min: 0.98}
      - {check: not_floating}
  - scene: empty_room
    text: "lying on the back"
    checks:
      - {check: relation, body_part: back, object_part: floor.surface, within: 0.03}
      - {check: torso, orientation: horizontal, tolerance: 20, facing: up}
      - {check: non_collision, min: 0.98}
      - {check: not_floating}
  - scene: empty_room
    text: "standing on the left leg"
    checks:
      - {check: relation, body_part: left_sole, object_part: floor.surface, within: 0.03}
      - {check: height, joint: right_ankle, min: 0.15}
      - {check: joint_angle, joint: left_knee, min: 150}
      - {check: torso, orientation: vertical, tolerance: 20}
      - {check: non_collision, min: 0.98}
      - {check: not_floating}
  - scene: empty_room
    text: "sitting on the floor"
    checks:
      - {check: relation, body_part: buttocks, object_part: floor.surface, within: 0.03}
      - {check: height, joint: pelvis, max: 0.3}
      - {check: torso, orientation: vertical, tolerance: 40}
      - {check: non_collision, min: 0.98}
      - {check: not_floating}
  - scene: empty_room
    text: "walking"
    checks:
      - {check: feet_on, part: floor.surface, within: 0.03, any: true}
      - {check: distance, joints: [left_ankle, right_ankle], min: 0.25}
      - {check: torso, orientation: vertical, tolerance: 20}
      - {check: non_collision, min: 0.98}
      - {check: not_floating}
