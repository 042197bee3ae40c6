# The motion suite: the seed's motion prompts, paraphrases and built-in scene motions,
# made by `interact animate`; checks (interact/motion/checks.py) look only at the frames.
# Tags: `seed` (the project's seed prompts), `scene` (built-in scene motions),
# `paraphrase` (another wording of a prompt above).
name: motions
kind: motion
description: text-to-motion prompts over the built-in scenes
defaults: {body: default, config: default, seed: 0, samples: 1}
prompts:
  - scene: empty_room
    text: "the person rises from a laying position and walks in a clockwise circle, and then lays back down the ground"
    tags: [seed]
    checks: &circle
      - {check: steps_hold}
      - {check: lying, at: start}
      - {check: lying, at: end}
      - {check: path, shape: circle, clockwise: true, radius: [1.0, 3.0]}
      - {check: metric, metric: penetration_max_m, max: 0.02}
      - {check: metric, metric: planted_skating_cm_s, max: 2.5}
  - scene: empty_room
    text: "someone gets up from lying on the floor, walks a clockwise circle and lies down again"
    tags: [seed, paraphrase]
    checks: *circle
  - scene: empty_room
    text: "a person does four jumping jacks then three front lunges"
    tags: [seed]
    checks:
      - {check: steps_hold}
      - {check: hand_peaks, hands: [left_wrist, right_wrist], count: 4}
      - {check: metric, metric: penetration_max_m, max: 0.02}
  - scene: empty_room
    text: "four star jumps and then three forward lunges"
    tags: [seed, paraphrase]
    checks:
      - {check: steps_hold}
      - {check: hand_peaks, hands: [left_wrist, right_wrist], count: 4}
  - scene: empty_room
    text: "a person waves his left hand repeatedly above his head"
    tags: [seed]
    checks:
      - {check: steps_hold}
      - {check: metric, metric: planted_skating_cm_s, max: 2.0}
  - scene: empty_room
    text: "the man is waving with his left hand raised over his head again and again"
    tags: [seed, paraphrase]
    checks:
      - {check: steps_hold}
  - scene: bench
    text: "walks to the bench and sits down"
    tags: [scene]
    checks:
      - {check: steps_hold}
      - {check: relation, body_part: buttocks, object_part: bench.seat, within: 0.03, at: end}
      - {check: metric, metric: penetration_max_m, max: 0.02}
      - {check: metric, metric: planted_skating_cm_s, max: 2.0}
  - scene: bench
    text: "a person strolls over to the bench and takes a seat"
    tags: [scene, paraphrase]
    checks:
      - {check: steps_hold}
      - {check: relation, body_part: buttocks, object_part: bench.seat, within: 0.03, at: end}
  - scene: bike
    text: "gets off the bike"
    tags: [scene]
    checks:
      - {check: steps_hold}
      - {check: relation, body_part: soles, object_part: floor.surface, within: 0.03, at: end}
      - {check: metric, metric: penetration_max_m, max: 0.02}
  - scene: stairs
    text: "climbs the stairs"
    tags: [scene]
    checks:
      - {check: steps_hold}
      - {check: rises, min: 0.6}
      - {check: metric, metric: penetration_max_m, max: 0.02}
  - scene: stairs
    text: "a person walks up the steps"
    tags: [scene, paraphrase]
    checks:
      - {check: steps_hold}
      - {check: rises, min: 0.6}
