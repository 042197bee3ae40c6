# The motion verb table: what each verb looks like, as data (like the pose action table).
#
# phrases:   words that name the verb in a step (matched on whole words, longest first).
# kind:      locomotion (a path on the floor: stride and cadence from the leg length),
#            state      (the step ends in a key state optimised with the pose optimiser; `prompt`
#                        is its text, `{object}` the object the step names or `default_object`),
#            cycle      (key poses repeated `count` times; `keys` are joint rotations in degrees,
#                        SMPL joint frames, `both_` mirrors a joint to the right side, a `side`
#                        verb writes its joints for the left and mirrors them for "right").
# froude:    walking speed as a Froude number v^2/(g L); step: step length in leg lengths.
# start:     the key state a step starts from when the sentence begins with it ("rises from a
#            laying position" starts lying; "gets off the bike" starts riding it).
# keys:      per key: pose, planted feet, lift (metres the body leaves the ground on the way to it),
#            hold (seconds), together (two joints that meet), reach ([joint, metres]: down to this height
#            over the floor), checks ([joint, above|below, joint, metres]).
# seconds:   time for the step (a cycle: per repetition).
walk:
  phrases: [walk, walks, walking, walked, stroll, strolls, strolling, go to, goes to, going to, heads to, heading to,
            moves to, moving to, approach, approaches, paces, pace, steps forward]
  kind: locomotion
  froude: 0.16
  step: 0.72
run:
  phrases: [run, runs, running, ran, sprint, sprints, sprinting, dash, dashes]
  kind: locomotion
  froude: 0.9
  step: 1.25
jog:
  phrases: [jog, jogs, jogging, jogged, trot, trots]
  kind: locomotion
  froude: 0.45
  step: 1.0
in_place_jog:
  phrases: [jogging in place, jogs in place, jog in place, running in place, runs in place, run in place,
            marching in place, marches in place, march in place]
  kind: cycle
  seconds: 0.7
  count: 4
  keys:
    - {pose: {left_hip: [-55, 0, 0], left_knee: [80, 0, 0], both_shoulder: [0, 0, -65], left_elbow: [0, -70, 0],
              right_elbow: [0, 70, 0], right_shoulder: [0, -25, -65]}, planted: [right],
       checks: [[left_knee, above, right_knee, 0.1]]}
    - {pose: {right_hip: [-55, 0, 0], right_knee: [80, 0, 0], both_shoulder: [0, 0, -65], left_elbow: [0, -70, 0],
              right_elbow: [0, 70, 0], left_shoulder: [0, 25, -65]}, planted: [left],
       checks: [[right_knee, above, left_knee, 0.1]]}
turn:
  phrases: [turn around, turns around, turning around, turn, turns, turning, spin, spins, rotates]
  kind: turn
  seconds: 1.2
sit_down:
  phrases: [sit down, sits down, sitting down, sat down, sit, sits, sitting, takes a seat, take a seat, seated]
  kind: state
  prompt: sitting on the {object}
  default_object: [sit, sitting]
  seconds: 1.6
stand_up:
  phrases: [stand up, stands up, standing up, stood up, gets up, get up, getting up, rise, rises, rising, rose,
            stand, stands, standing, get off, gets off, getting off, climbs off, climb off, dismount, dismounts]
  kind: state
  prompt: standing
  seconds: 1.6
lie_down:
  phrases: [lie down, lies down, lying down, lay down, lays down, laying down, lays back down, lies back down,
            lie, lies, lying, lay, lays, laying, reclines, recline]
  kind: state
  prompt: lying on the {object}
  default_object: [lie, lying]
  seconds: 2.0
kneel_down:
  phrases: [kneel down, kneels down, kneeling down, knelt down, kneel, kneels, kneeling, knelt]
  kind: state
  prompt: kneeling on the floor
  seconds: 1.4
squat:
  phrases: [squat down, squats down, squat, squats, squatting, crouch, crouches, crouching, crouched]
  kind: state
  prompt: squatting
  seconds: 1.2
step_onto:
  phrases: [step onto, steps onto, stepping onto, step on, steps on, climbs onto, climb onto, gets onto, get onto,
            stands on, stand on]
  kind: state
  prompt: standing on the {object}
  default_object: [stand_on]
  seconds: 1.4
climb:
  phrases: [climb up, climbs up, climbing up, climb, climbs, climbing, go up, goes up, walks up, walk up, ascend,
            ascends, ascending]
  kind: locomotion
  froude: 0.1
  step: 0.62
  climb: true
ride:
  phrases: [ride, rides, riding, cycles, cycling, gets on the bike, mounts, mount]
  kind: state
  prompt: riding the {object}
  default_object: [ride, riding]
  seconds: 2.0
play:
  phrases: [play, plays, playing, starts playing, start playing, begins playing]
  kind: state
  prompt: sitting and playing the {object}, fingers on the keys
  default_object: [play]
  seconds: 1.6
pick_up:
  phrases: [pick up, picks up, picking up, picked up, pick something up, picks something up, bends down, bend down,
            bends over, bend over, scoops up, scoop up, reaches down, reach down]
  kind: cycle
  seconds: 2.2
  count: 1
  keys:
    - {pose: {spine1: [45, 0, 0], spine2: [25, 0, 0], spine3: [15, 0, 0], both_hip: [-55, 0, 0], both_knee: [55, 0, 0],
              both_ankle: [15, 0, 0], both_shoulder: [0, 0, -75], right_shoulder: [0, 40, -80], right_elbow: [0, 5, 0]},
       planted: [left, right], hold: 0.4, reach: [right_wrist, 0.12],
       checks: [[right_wrist, below, right_knee, 0.0]]}
jump:
  phrases: [jump, jumps, jumping, hops, hop, hopping, leaps, leap, leaping]
  kind: cycle
  seconds: 1.1
  count: 1
  keys:
    - {pose: {both_hip: [-50, 0, 0], both_knee: [85, 0, 0], both_ankle: [25, 0, 0], spine1: [25, 0, 0],
              both_shoulder: [0, 50, -60]}, planted: [left, right]}
    - {pose: {both_shoulder: [0, -60, -20], both_ankle: [-20, 0, 0]}, lift: 0.25, planted: []}
    - {pose: {both_hip: [-40, 0, 0], both_knee: [65, 0, 0], both_ankle: [20, 0, 0], spine1: [15, 0, 0],
              both_shoulder: [0, 0, -60]}, planted: [left, right]}
jumping_jack:
  phrases: [jumping jacks, jumping jack, star jumps, star jump]
  kind: cycle
  seconds: 0.9
  count: 4
  keys:
    - {pose: {both_hip: [0, 0, 18], both_collar: [0, 0, 25], both_shoulder: [0, 0, 80], both_elbow: [0, -10, 0]},
       lift: 0.08, planted: [left, right], checks: [[left_wrist, above, head, 0.05], [right_wrist, above, head, 0.05]]}
    - {pose: {both_shoulder: [0, 0, -70]}, lift: 0.08, planted: [left, right]}
lunge:
  phrases: [front lunges, front lunge, forward lunges, forward lunge, lunges, lunge, lunging]
  kind: cycle
  seconds: 1.6
  count: 1
  keys:
    - {pose: {right_hip: [-85, 0, 0], right_knee: [90, 0, 0], right_ankle: [5, 0, 0], left_hip: [10, 0, 0],
              left_knee: [85, 0, 0], left_ankle: [-30, 0, 0], left_foot: [-25, 0, 0], both_shoulder: [0, 0, -70]},
       planted: [left], hold: 0.25, checks: [[right_knee, above, left_knee, 0.25]]}
    - {pose: {both_shoulder: [0, 0, -65]}, planted: [left]}
wave:
  phrases: [waves, wave, waving, waved]
  kind: cycle
  side: left
  seconds: 0.6
  count: 4
  keys:
    - {pose: {left_collar: [0, 0, 25], left_shoulder: [0, 0, 95], left_elbow: [0, -15, 0], left_wrist: [0, 0, 25],
              right_shoulder: [0, 0, -65]}, planted: [left, right], checks: [[left_wrist, above, head, 0.05]]}
    - {pose: {left_collar: [0, 0, 25], left_shoulder: [0, 0, 60], left_elbow: [0, -35, 0], left_wrist: [0, 0, -25],
              right_shoulder: [0, 0, -65]}, planted: [left, right], checks: [[left_wrist, above, head, 0.05]]}
clap:
  phrases: [claps, clap, clapping, clapped, applauds, applaud]
  kind: cycle
  seconds: 0.5
  count: 4
  keys:
    - {pose: {both_shoulder: [0, -70, -25], both_elbow: [0, -45, 0]}, planted: [left, right]}
    - {pose: {both_shoulder: [0, -80, -15], both_elbow: [0, -25, 0]}, planted: [left, right], together: [left_wrist, right_wrist]}
