# The motion verb table: what each verb looks like, as data (like the pose action table).
#
# phrases:   words that name the verb in a step (matched on whole words, longest first).
# weak:      words that name the verb only when the clause names no other ("goes two steps" walks,
#            "goes down on his knees" kneels).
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
# strides:   a locomotion's length in steps when the sentence gives none (a walk is several strides).
# push:      the verb is something done to the body ("gets pushed from behind"): it stumbles the way
#            the push goes.
# travels:   a cycle that moves the body this far (metres) when the sentence gives it a direction
#            ("jumps forward"): the keys from the first airborne one on land there.
# variants:  other keys for a cycle when its clause matches `when` (a regular expression: "claps above the head").
# side:      a one-sided cycle's default side; its keys are written for the left ("both hands": both).
walk:
  phrases: [walk, walks, walking, walked, walkes, stroll, strolls, strolling, go to, goes to, going to, heads to,
            heading to, moves to, moving to, approach, approaches, paces, pace, steps forward, step, steps, stepping,
            stepped, takes a step, goes forward, go forward, goes forwards, goes straight, goes backward, goes backwards,
            goes back, go back, goes sideways, goes left, goes right, goes in a, goes around, goes four, moves forward,
            moves forwards, moving forward, moves backward, moves backwards, moves back, moves sideways, moves in a,
            moves left, moves right, comes back, come back, coming back, returns, return, returning, marches, march,
            marching, shuffles, shuffling, tiptoes, sneaks, limps, limping, sidestep, sidesteps, side step, side steps,
            backs off, backing off, backs away, backing away, retreats, retreating, makes a step, makes two steps,
            strides, striding, wanders, makes a few steps, does a step, does two steps]
  weak: [goes, go, going, moves, move, moving, carries, carrying, makes, proceeds, continues, comes, travels, passes]
  kind: locomotion
  froude: 0.16
  step: 0.72
  strides: 4
stumble:
  phrases: [stumble, stumbles, stumbling, stumbled, staggers, stagger, staggering, trips, tripping, tumbles, tumbling,
            gets pushed, get pushed, gets a push, receives a push, gets a slight push, receives a slight push, gets punched,
            is pushed, is being pushed, being pushed, pushed, gets shoved, is shoved, shoved, gets bumped, is bumped]
  kind: locomotion
  froude: 0.3
  step: 0.55
  strides: 2
  push: true
stop:
  phrases: [stop, stops, stopped, stopping, stands still, stand still, standing still, halts, halt, waits, wait,
            waiting, pauses, pause, remains standing, stays, recovers, recover, regains balance, regains his balance,
            regains her balance, keeps balance, catches himself, catches herself, comes to rest, comes to a stop,
            compensates, gains balance, gains his balance, gains her balance, balancing itself, keeps his balance,
            keeps her balance, keeps its balance, stands there, stands upright, remains]
  kind: state
  prompt: standing
  seconds: 0.8
run:
  phrases: [run, runs, running, ran, sprint, sprints, sprinting, dash, dashes, rushes, hurries]
  kind: locomotion
  froude: 0.9
  step: 1.25
jog:
  phrases: [jog, jogs, jogging, jogged, joggs, trot, trots]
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
              right_elbow: [0, 70, 0], right_shoulder: [0, -25, 65]}, planted: [right],
       checks: [[left_knee, above, right_knee, 0.1]]}
    - {pose: {right_hip: [-55, 0, 0], right_knee: [80, 0, 0], both_shoulder: [0, 0, -65], left_elbow: [0, -70, 0],
              right_elbow: [0, 70, 0], left_shoulder: [0, 25, -65]}, planted: [left],
       checks: [[right_knee, above, left_knee, 0.1]]}
turn:
  phrases: [turn around, turns around, turning around, turn, turns, turning, turned, spin, spins, spinning, rotates,
            rotate, rotating, turns on the spot, turns round, turn round, curve, whirls around, change of direction,
            changes direction, changes its direction, changes his direction]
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
  phrases: [kneel down, kneels down, kneeling down, knelt down, kneel, kneels, kneeling, knelt, on his knees,
            on her knees, on its knees, on their knees, on the knees, to his knees, to her knees, to its knees,
            to the knees, on one knee, on his knee, on her knee]
  kind: state
  prompt: kneeling on the floor
  seconds: 1.4
squat:
  phrases: [squat down, squats down, squat, squats, squatting, squatted, squad, squads, crouch, crouches, crouching,
            crouched, ducks, ducking, knee bends, knee bend, bends his knees, bends her knees, bends the knees, bending the knees,
            goes down into a squat]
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
            ascends, ascending, walks upstairs, walk upstairs, walking upstairs, goes upstairs, go upstairs, going upstairs,
            runs upstairs, climbs upstairs]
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
              both_ankle: [15, 0, 0], both_shoulder: [0, 0, -75], right_shoulder: [0, 40, 80], right_elbow: [0, 5, 0]},
       planted: [left, right], hold: 0.4, reach: [right_wrist, 0.12],
       checks: [[right_wrist, below, right_knee, 0.0]]}
jump:
  phrases: [jump, jumps, jumping, jumped, hops, hop, hopping, hopped, leaps, leap, leaping, leaped, skips, skip]
  kind: cycle
  travels: 0.4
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
              right_shoulder: [0, 0, 65]}, planted: [left, right],
       checks: [[left_wrist, above, head, 0.05], [right_wrist, below, right_shoulder, 0.1]]}
    - {pose: {left_collar: [0, 0, 25], left_shoulder: [0, 0, 60], left_elbow: [0, -35, 0], left_wrist: [0, 0, -25],
              right_shoulder: [0, 0, 65]}, planted: [left, right],
       checks: [[left_wrist, above, head, 0.05], [right_wrist, below, right_shoulder, 0.1]]}
clap:
  phrases: [claps, clap, clapping, clapped, applauds, applaud]
  kind: cycle
  seconds: 0.5
  count: 4
  keys:
    - {pose: {both_shoulder: [0, -70, -25], both_elbow: [0, -45, 0]}, planted: [left, right]}
    - {pose: {both_shoulder: [0, -80, -15], both_elbow: [0, -25, 0]}, planted: [left, right], together: [left_wrist, right_wrist]}
  variants:
    - when: \b(?:above|over) (?:his |her |its |their |the )?head\b
      keys:
        - {pose: {both_collar: [0, 0, 25], both_shoulder: [0, 0, 50], both_elbow: [0, -10, 0]}, planted: [left, right],
           checks: [[left_wrist, above, head, 0.05], [right_wrist, above, head, 0.05]]}
        - {pose: {both_collar: [0, 0, 25], both_shoulder: [0, 0, 80], both_elbow: [0, -10, 0]}, planted: [left, right],
           together: [left_wrist, right_wrist], checks: [[left_wrist, above, head, 0.05]]}
bow:
  phrases: [bow, bows, bowing, bowed, takes a bow, take a bow, bends forward, bends forwards, bending forward, bent forward,
            leans forward, leaning forward, bending over, bends his upper body, bends the upper body,
            curtsies, nods]
  kind: cycle
  seconds: 1.8
  count: 1
  keys:
    - {pose: {spine1: [30, 0, 0], spine2: [15, 0, 0], spine3: [10, 0, 0], neck: [10, 0, 0], both_shoulder: [0, 0, -75]},
       planted: [left, right], hold: 0.5, checks: [[head, below, pelvis, -0.5]]}
kick:
  phrases: [kick, kicks, kicking, kicked, sidekick, side kick, jump kick]
  kind: cycle
  side: right
  seconds: 1.0
  count: 1
  keys:
    - {pose: {left_hip: [-25, 0, 0], left_knee: [70, 0, 0], both_shoulder: [0, 0, -65]}, planted: [right]}
    - {pose: {left_hip: [-75, 0, 0], left_knee: [5, 0, 0], left_ankle: [-10, 0, 0], both_shoulder: [0, 0, -60]},
       planted: [right], checks: [[left_ankle, above, right_knee, 0.0]]}
throw:
  phrases: [throw, throws, throwing, threw, tosses, toss, tossing, hurls, pitches]
  kind: cycle
  side: right
  seconds: 0.9
  count: 1
  keys:
    - {pose: {left_collar: [0, 0, 20], left_shoulder: [0, 30, 80], left_elbow: [0, -90, 0], right_shoulder: [0, 0, 65]},
       planted: [left, right], checks: [[left_wrist, above, left_shoulder, 0.1]]}
    - {pose: {left_shoulder: [0, -80, 10], left_elbow: [0, -10, 0], spine2: [10, 0, 0], right_shoulder: [0, 0, 65]},
       planted: [left, right]}
dance:
  phrases: [dance, dances, dancing, danced, waltzes, waltz, waltzing, sways, swaying, grooves]
  kind: cycle
  seconds: 0.8
  count: 4
  keys:
    - {pose: {both_shoulder: [0, -20, -30], both_elbow: [0, -60, 0], spine1: [0, 0, 8], left_hip: [0, 0, 10]},
       lift: 0.04, planted: [left, right]}
    - {pose: {both_shoulder: [0, -20, -30], both_elbow: [0, -60, 0], spine1: [0, 0, -8], right_hip: [0, 0, -10]},
       lift: 0.04, planted: [left, right]}
crawl:
  phrases: [crawl, crawls, crawling, crawled, on all fours, on hands and knees, on his hands and knees]
  kind: state
  prompt: on all fours
  seconds: 2.0
balance:
  phrases: [balances on one leg, balancing on one leg, stands on one leg, standing on one leg, on one leg,
            balances on one foot, stands on one foot, balances on the left leg, balances on the right leg]
  kind: state
  prompt: standing on one leg
  seconds: 1.2
raise_arms:
  phrases: [raises his arms, raises her arms, raises both arms, raises the arms, raise his arms, lifts his arms,
            lifts her arms, lifts both arms, raises his hands, raises her hands, raises both hands, puts his hands up,
            puts her hands up, hands up, arms up, stretches his arms up, stretches her arms up, raises their arms,
            lifts their arms, raise their arms, raises its arms, lifts its arms, stretches, stretching, stretches his body,
            stretches her body]
  kind: state
  prompt: standing with both arms raised above the head
  seconds: 1.0
lower_arms:
  phrases: [lowers his arms, lowers her arms, lowers the arms, lowers both arms, lowers them, lowers his hands,
            lowers her hands, moves them back down, moves them down, puts them down, puts them back down, brings them down,
            brings them back down, takes them down, lets them sink, lets them fall, drops his arms, drops her arms,
            puts his arms down, puts her arms down, arms down]
  kind: state
  prompt: standing
  seconds: 1.0
punch:
  phrases: [punch, punches, punching, punched, boxes, boxing, jabs, jab, strikes, strikes out, hits, hitting]
  kind: cycle
  side: right
  seconds: 0.7
  count: 1
  keys:
    - {pose: {left_shoulder: [0, -60, -30], left_elbow: [0, -120, 0], right_shoulder: [0, 0, 65]}, planted: [left, right]}
    - {pose: {left_shoulder: [0, -90, 0], left_elbow: [0, -5, 0], right_shoulder: [0, 0, 65]}, planted: [left, right],
       checks: [[left_wrist, above, left_hip, 0.3]]}
wipe:
  phrases: [wipe, wipes, wiping, wiped, cleans, cleaning, polishes, polishing, scrubs, scrubbing, stirs, stirring]
  kind: cycle
  side: right
  seconds: 0.8
  count: 3
  keys:
    - {pose: {left_shoulder: [0, -50, -45], left_elbow: [0, -30, 0], right_shoulder: [0, 0, 65]}, planted: [left, right]}
    - {pose: {left_shoulder: [0, -85, -45], left_elbow: [0, -30, 0], right_shoulder: [0, 0, 65]}, planted: [left, right]}
look_around:
  phrases: [looks around, look around, looking around, looks to the left, looks to the right, looks left, looks right,
            turns his head, turns her head, turns the head, shakes his head, shakes her head, shakes the head]
  kind: cycle
  seconds: 1.0
  count: 2
  keys:
    - {pose: {neck: [0, 35, 0], head: [0, 20, 0], both_shoulder: [0, 0, -70]}, planted: [left, right]}
    - {pose: {neck: [0, -35, 0], head: [0, -20, 0], both_shoulder: [0, 0, -70]}, planted: [left, right]}
