# Sentences people wrote for motion clips (the KIT Motion-Language data set), made by `interact animate`.
# The sentences are not shipped: each prompt names one (`sentence: CLIP/N`, the N-th sentence written
# for clip CLIP) and the suite reads it from ../shared/data/sentences/kitml.tsv at load time; without
# that file the suite is skipped. Checks (interact/motion/checks.py) look only at the frames and say
# what any body doing the sentence must show; they were written before any of these was run.
# Tags: the kind of sentence (walk, direction, turn, return, count, run, jump, state, bow, arm, leg,
# push, stairs, other).
name: kit
kind: motion
description: sentences from the KIT Motion-Language data set (read from ../shared), checked on the frames
sentences: ../shared/data/sentences/kitml.tsv
defaults: {body: default, config: default, seed: 0, samples: 1}
prompts:
  # ------------------------------------------------------------- walking, with counts and speeds
  - {scene: empty_room, sentence: 00002/0, tags: [walk, count], checks: [{check: steps_hold}, {check: moves, direction: forward, min: 1.5}]}
  - {scene: empty_room, sentence: 00007/0, tags: [walk, count], checks: [{check: steps_hold}, {check: moves, direction: forward, min: 1.5}]}
  - {scene: empty_room, sentence: 00008/0, tags: [walk, count], checks: [{check: steps_hold}, {check: moves, direction: forward, min: 1.5}]}
  - {scene: empty_room, sentence: 00004/0, tags: [walk], checks: [{check: steps_hold}, {check: moves, direction: forward, min: 1.0}]}
  - {scene: empty_room, sentence: 00003/0, tags: [walk], checks: [{check: steps_hold}, {check: moves, direction: forward, min: 1.0}]}
  - {scene: empty_room, sentence: 00148/0, tags: [walk, turn, count], checks: [{check: steps_hold}, {check: turns, min: -135, max: -45}]}
  # ------------------------------------------------------------- directions
  - {scene: empty_room, sentence: 00015/0, tags: [direction], checks: [{check: steps_hold}, {check: moves, direction: backward, min: 0.8}]}
  - {scene: empty_room, sentence: 00011/0, tags: [direction, count], checks: [{check: steps_hold}, {check: moves, direction: backward, min: 1.2}, {check: turns, absolute: true, max: 30}]}
  - {scene: empty_room, sentence: 00014/0, tags: [direction, count], checks: [{check: steps_hold}, {check: moves, direction: backward, min: 1.2}, {check: turns, absolute: true, max: 30}]}
  - {scene: empty_room, sentence: 00016/8, tags: [direction, count], checks: [{check: steps_hold}, {check: moves, direction: backward, min: 0.6}]}
  - {scene: empty_room, sentence: 00050/1, tags: [direction], checks: [{check: steps_hold}, {check: moves, direction: backward, min: 0.8}]}
  - {scene: empty_room, sentence: 00336/2, tags: [direction, count], checks: [{check: steps_hold}, {check: moves, direction: backward, min: 1.5}]}
  - {scene: empty_room, sentence: 01022/1, tags: [direction], checks: [{check: steps_hold}, {check: moves, direction: left, min: 0.15}, {check: turns, absolute: true, max: 30}]}
  - {scene: empty_room, sentence: 01128/0, tags: [direction], checks: [{check: steps_hold}, {check: moves, direction: left, min: 0.15}, {check: turns, absolute: true, max: 30}]}
  - {scene: empty_room, sentence: 01024/1, tags: [direction], checks: [{check: steps_hold}, {check: moves, direction: any, max: 0.3}, {check: turns, absolute: true, max: 30}]}
  - {scene: empty_room, sentence: 01017/1, tags: [direction, return], checks: [{check: steps_hold}, {check: moves, direction: any, max: 0.3}]}
  # ------------------------------------------------------------- turning
  - {scene: empty_room, sentence: 00139/2, tags: [turn], checks: [{check: steps_hold}, {check: turns, min: 45, max: 135}]}
  - {scene: empty_room, sentence: 00250/0, tags: [turn], checks: [{check: steps_hold}, {check: turns, min: 45, max: 135}]}
  - {scene: empty_room, sentence: M00358/2, tags: [turn], checks: [{check: steps_hold}, {check: turns, min: -135, max: -45}]}
  - {scene: empty_room, sentence: 00061/5, tags: [turn], checks: [{check: steps_hold}, {check: turns, absolute: true, min: 150}]}
  - {scene: empty_room, sentence: M00472/1, tags: [turn], checks: [{check: steps_hold}, {check: turns, absolute: true, min: 150}]}
  - {scene: empty_room, sentence: 00023/0, tags: [turn, walk], checks: [{check: steps_hold}, {check: path, shape: circle, clockwise: false, radius: [0.5, 4.0]}]}
  - {scene: empty_room, sentence: 00030/0, tags: [turn, walk], checks: [{check: steps_hold}, {check: path, shape: circle, clockwise: true, radius: [0.5, 4.0]}]}
  - {scene: empty_room, sentence: 00022/1, tags: [turn, walk], checks: [{check: steps_hold}, {check: path, shape: circle, clockwise: false, radius: [0.5, 4.0]}]}
  # ------------------------------------------------------------- there and back
  - {scene: empty_room, sentence: 00721/0, tags: [return, turn], checks: [{check: steps_hold}, {check: turns, absolute: true, min: 150}, {check: moves, direction: any, max: 1.0}]}
  - {scene: empty_room, sentence: 00467/1, tags: [return, turn], checks: [{check: steps_hold}, {check: turns, absolute: true, min: 150}, {check: moves, direction: any, max: 1.0}]}
  - {scene: empty_room, sentence: 00483/2, tags: [return, turn], checks: [{check: steps_hold}, {check: turns, absolute: true, min: 150}, {check: moves, direction: any, max: 1.0}]}
  - {scene: empty_room, sentence: 00719/1, tags: [return, turn], checks: [{check: steps_hold}, {check: turns, absolute: true, min: 150}, {check: moves, direction: any, max: 1.0}]}
  - {scene: empty_room, sentence: 01080/1, tags: [return, turn], checks: [{check: steps_hold}, {check: turns, absolute: true, min: 150}, {check: moves, direction: any, max: 0.6}]}
  - {scene: empty_room, sentence: M01087/0, tags: [return, turn], checks: [{check: steps_hold}, {check: turns, absolute: true, min: 150}, {check: moves, direction: any, max: 1.0}]}
  - {scene: empty_room, sentence: M00997/0, tags: [return, turn], checks: [{check: steps_hold}, {check: turns, absolute: true, min: 150}, {check: moves, direction: any, max: 0.6}]}
  - {scene: empty_room, sentence: M02024/1, tags: [return, turn, count], checks: [{check: steps_hold}, {check: turns, absolute: true, min: 150}, {check: moves, direction: any, max: 0.8}]}
  # ------------------------------------------------------------- running and jumping
  - {scene: empty_room, sentence: 00447/1, tags: [run], checks: [{check: steps_hold}, {check: moves, direction: forward, min: 2.0}]}
  - {scene: empty_room, sentence: 00448/0, tags: [run], checks: [{check: steps_hold}, {check: moves, direction: forward, min: 2.0}]}
  - {scene: empty_room, sentence: 00452/1, tags: [run], checks: [{check: steps_hold}, {check: moves, direction: forward, min: 1.5}]}
  - {scene: empty_room, sentence: 01316/0, tags: [jump], checks: [{check: steps_hold}, {check: lifts, joint: left_ankle, by: 0.08}, {check: lifts, joint: right_ankle, by: 0.08}]}
  - {scene: empty_room, sentence: 01320/2, tags: [jump], checks: [{check: steps_hold}, {check: lowers, joint: pelvis, by: 0.1}, {check: lifts, joint: left_ankle, by: 0.08}, {check: lifts, joint: right_ankle, by: 0.08}]}
  - {scene: empty_room, sentence: 01321/0, tags: [jump, direction], checks: [{check: steps_hold}, {check: lifts, joint: left_ankle, by: 0.08}, {check: moves, direction: forward, min: 0.2}]}
  - {scene: empty_room, sentence: 01322/6, tags: [jump, direction], checks: [{check: steps_hold}, {check: lifts, joint: right_ankle, by: 0.08}, {check: moves, direction: forward, min: 0.2}]}
  # ------------------------------------------------------------- states: kneel, squat, sit, lie, crawl
  - {scene: empty_room, sentence: M02107/1, tags: [state], checks: [{check: steps_hold}, {check: lowers, joint: pelvis, by: 0.3}]}
  - {scene: empty_room, sentence: 02061/0, tags: [state], checks: [{check: steps_hold}, {check: rises, min: 0.25}]}
  - {scene: empty_room, sentence: M02072/1, tags: [state], checks: [{check: steps_hold}, {check: rises, min: 0.25}]}
  - {scene: empty_room, sentence: M01295/2, tags: [state], checks: [{check: steps_hold}, {check: lowers, joint: pelvis, by: 0.25}]}
  - {scene: empty_room, sentence: 01295/0, tags: [state], checks: [{check: steps_hold}, {check: lowers, joint: pelvis, by: 0.25}, {check: moves, direction: any, max: 0.3}, {check: ends, joint: head, above: pelvis, by: 0.45}]}
  - {scene: empty_room, sentence: 02928/0, tags: [state], checks: [{check: steps_hold}, {check: lowers, joint: pelvis, by: 0.5}, {check: ends, joint: head, above: pelvis, by: 0.45}]}
  - {scene: empty_room, sentence: 03712/0, tags: [state], checks: [{check: steps_hold}, {check: lowers, joint: pelvis, by: 0.6}, {check: ends, joint: head, above: pelvis, by: 0.45}]}
  - {scene: empty_room, sentence: M02095/4, tags: [state], checks: [{check: steps_hold}, {check: lying, at: end}, {check: moves, direction: forward, min: 0.5}]}
  - {scene: empty_room, sentence: 02076/1, tags: [state], checks: [{check: steps_hold}, {check: lowers, joint: pelvis, by: 0.3}]}
  # ------------------------------------------------------------- bows
  - {scene: empty_room, sentence: 01263/2, tags: [bow], checks: [{check: steps_hold}, {check: leans, direction: forward, min: 25}]}
  - {scene: empty_room, sentence: 01268/2, tags: [bow], checks: [{check: steps_hold}, {check: leans, direction: forward, min: 25}]}
  - {scene: empty_room, sentence: 01267/3, tags: [bow], checks: [{check: steps_hold}, {check: leans, direction: forward, min: 10}]}
  # ------------------------------------------------------------- arms: waves, claps, throws, raising
  - {scene: empty_room, sentence: 01387/0, tags: [arm], checks: [{check: steps_hold}, {check: rises_above, joint: left_wrist, over: left_shoulder, count: 1}, {check: rises_above, joint: right_wrist, over: right_shoulder, count: 0, max: 0}]}
  - {scene: empty_room, sentence: 01393/1, tags: [arm], checks: [{check: steps_hold}, {check: rises_above, joint: left_wrist, over: left_shoulder, count: 1}, {check: rises_above, joint: right_wrist, over: right_shoulder, count: 0, max: 0}]}
  - {scene: empty_room, sentence: 01379/1, tags: [arm], checks: [{check: steps_hold}, {check: rises_above, joint: right_wrist, over: right_shoulder, count: 1}, {check: rises_above, joint: left_wrist, over: left_shoulder, count: 0, max: 0}]}
  - {scene: empty_room, sentence: M01407/2, tags: [arm], checks: [{check: steps_hold}, {check: rises_above, joint: left_wrist, over: left_shoulder, count: 1}, {check: rises_above, joint: right_wrist, over: right_shoulder, count: 1}]}
  - {scene: empty_room, sentence: 00651/1, tags: [arm], checks: [{check: steps_hold}, {check: rises_above, joint: left_wrist, over: head, count: 1}, {check: rises_above, joint: right_wrist, over: head, count: 1}]}
  - {scene: empty_room, sentence: M02174/0, tags: [arm], checks: [{check: steps_hold}, {check: rises_above, joint: left_wrist, over: left_shoulder, count: 1}, {check: rises_above, joint: right_wrist, over: right_shoulder, count: 1}, {check: ends, joint: left_wrist, below: left_shoulder, by: 0.2}, {check: ends, joint: right_wrist, below: right_shoulder, by: 0.2}]}
  # ------------------------------------------------------------- legs: kicks
  - {scene: empty_room, sentence: M01274/1, tags: [leg], checks: [{check: steps_hold}, {check: rises_above, joint: left_ankle, over: right_knee, count: 1}]}
  - {scene: empty_room, sentence: 01272/0, tags: [leg], checks: [{check: steps_hold}, {check: rises_above, joint: right_ankle, over: left_knee, count: 1}]}
  # ------------------------------------------------------------- pushed, stumbling
  - {scene: empty_room, sentence: M01776/1, tags: [push], checks: [{check: steps_hold}, {check: moves, direction: forward, min: 1.0}]}
  - {scene: empty_room, sentence: 01840/2, tags: [push, direction], checks: [{check: steps_hold}, {check: moves, direction: backward, min: 0.3}]}
  - {scene: empty_room, sentence: 01735/0, tags: [push], checks: [{check: steps_hold}, {check: moves, direction: forward, min: 0.3}]}
  - {scene: empty_room, sentence: M01958/2, tags: [push, direction], checks: [{check: steps_hold}, {check: moves, direction: any, min: 0.2}, {check: turns, absolute: true, max: 45}]}
  # ------------------------------------------------------------- stairs and picking up
  - {scene: stairs, sentence: 03258/0, tags: [stairs], checks: [{check: steps_hold}, {check: rises, min: 0.3}]}
  - {scene: stairs, sentence: 03860/0, tags: [stairs], checks: [{check: steps_hold}, {check: rises, min: 0.3}]}
  - {scene: empty_room, sentence: M02874/0, tags: [other], checks: [{check: steps_hold}, {check: lowers, joint: head, by: 0.4}, {check: ends, joint: head, above: pelvis, by: 0.45}]}
  - {scene: empty_room, sentence: 01015/1, tags: [arm, walk], checks: [{check: steps_hold}, {check: rises_above, joint: left_wrist, over: head, count: 1}, {check: moves, direction: forward, min: 0.2}]}
