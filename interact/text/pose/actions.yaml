# The action library: poses named by what the person does.
#
# Each entry is one action:
#   phrases:   several ordinary phrasings (prompts are matched to them by MiniLM similarity, so
#              unlisted paraphrases still land; side words are left out, the prompt's own decide)
#   posecodes: posecode ids (interact.text.pose.posecodes.IDS) that must hold; "{s}" is the acting
#              side, "{o}" the other one
#   touches:   "BODY_PART SURFACE": a body part resting on another part of the body
#              (interact.body.self_contact.surface names: any body-part group, forehead, eyes,
#              mouth, chin, crown, left_ear/right_ear, left_hip/right_hip)
#   side:      the acting side when the prompt names none (default right)
#   posture:   the whole-body posture it implies (sitting, kneeling, lying), if any
#   holds:     a hand-held object it usually involves (a prop, never looked for in the scene)
# To add an action, add an entry; tests/text/test_actions.py checks every entry.

saluting:
  phrases: [saluting, giving a military salute, saluting like a soldier, hand raised to the brow in a salute]
  posecodes: ["{s}_elbow_bent", "{o}_arm_down"]
  touches: ["{s}_hand forehead"]
waving:
  phrases: [waving, waving hello, waving goodbye, waving the hand in greeting]
  posecodes: ["{s}_hand_above_head", "{s}_elbow_bent", "{o}_arm_down"]
praying:
  phrases: [praying, hands pressed together in prayer, palms together in front of the chest, praying hands at the chest]
  posecodes: [hands_together, left_hand_at_chest, right_hand_at_chest, left_elbow_bent, right_elbow_bent]
  touches: [left_palm right_palm]
phone_call:
  phrases: [talking on the phone, making a phone call, holding a phone to the ear, on a call with the phone at the ear]
  posecodes: ["{s}_elbow_bent", "{o}_arm_down"]
  touches: ["{s}_hand {s}_ear"]
  holds: phone
thinking:
  phrases: [thinking, hand on the chin, pondering with the chin in the hand, resting the chin on the hand]
  posecodes: ["{s}_elbow_bent", "{s}_hand_near_face"]
  touches: ["{s}_hand chin"]
shrugging:
  phrases: [shrugging, shrugging the shoulders, a shrug with the palms up, a puzzled shrug with raised palms]
  posecodes: [left_elbow_right_angle, right_elbow_right_angle, left_hand_low]
stretching_up:
  phrases: [stretching, stretching the arms overhead, a full-body stretch reaching up, stretching upward after waking]
  posecodes: [arms_raised, left_elbow_straight, right_elbow_straight]
yawning:
  phrases: [yawning, covering a yawn with the hand, a big yawn, tired and yawning]
  posecodes: ["{s}_elbow_bent"]
  touches: ["{s}_hand mouth"]
hands_in_pockets:
  phrases: [hands in the pockets, with the hands in the trouser pockets, hands tucked into the pockets, standing casually with hands in pockets]
  posecodes: [left_arm_down, right_arm_down]
  touches: [left_hand left_hip, right_hand right_hip]
hugging_oneself:
  phrases: [hugging oneself, arms wrapped around the body, self hug, holding oneself with crossed arms on the shoulders]
  posecodes: [left_hand_across, right_hand_across]
  touches: [left_hand right_shoulder, right_hand left_shoulder]
boxing_guard:
  phrases: [boxing guard, fists up like a boxer, in a fighting stance with fists raised, guarding the face with the fists]
  posecodes: [left_hand_near_face, right_hand_near_face, left_elbow_bent, right_elbow_bent]
throwing:
  phrases: [throwing a ball, winding up to throw, throwing overhand, about to throw]
  posecodes: ["{s}_hand_above_head", "{s}_elbow_bent", "{o}_arm_forward", "{o}_foot_forward"]
  holds: ball
catching:
  phrases: [catching a ball, ready to catch, arms out in front to catch, reaching out to catch something]
  posecodes: [left_arm_forward, right_arm_forward, hands_shoulder_width]
tree_pose:
  phrases: [tree pose, the yoga tree pose, standing on one leg with the foot on the other thigh, vrksasana]
  side: right
  posecodes: ["standing_on_{o}_leg", "{s}_knee_bent", left_hand_at_chest, right_hand_at_chest]
  touches: ["{s}_foot {o}_thigh", left_palm right_palm]
warrior_one:
  phrases: [warrior I pose, the first warrior pose, yoga warrior pose with arms overhead, lunging with the arms raised in yoga]
  posecodes: ["lunging_{s}", arms_raised]
warrior_two:
  phrases: [warrior II pose, the second warrior pose, yoga warrior with arms stretched out, lunge with the arms out to the sides]
  posecodes: ["lunging_{s}", t_pose]
downward_dog:
  phrases: [downward dog, downward facing dog, yoga downward dog pose, hands and feet on the floor with the hips up high]
  posecodes: [torso_lean_forward, left_hand_on_ground, right_hand_on_ground, left_foot_on_ground, right_foot_on_ground, left_knee_straight, right_knee_straight]
childs_pose:
  phrases: [child's pose, yoga child pose, kneeling folded forward with the arms stretched ahead, resting in child's pose]
  posture: kneeling
  posecodes: [left_knee_on_ground, right_knee_on_ground, left_knee_fully_bent, right_knee_fully_bent, torso_lean_forward, left_hand_on_ground, right_hand_on_ground]
cross_legged:
  phrases: [sitting cross-legged, sitting with crossed legs on the floor, sitting tailor style, sitting indian style]
  posture: sitting
  posecodes: [sitting_on_ground, knees_apart, left_knee_fully_bent, right_knee_fully_bent]
meditating:
  phrases: [meditating, meditating in the lotus position, sitting in meditation with the hands on the knees, lotus pose]
  posture: sitting
  posecodes: [sitting_on_ground, knees_apart, left_knee_fully_bent, right_knee_fully_bent]
  touches: [left_hand left_knee, right_hand right_knee]
legs_crossed_seated:
  phrases: [legs crossed, sitting with the legs crossed, one leg crossed over the other, crossing the legs on a chair]
  posture: sitting
  side: right
  posecodes: [knees_together, "{s}_leg_crossed"]
  touches: ["{s}_thigh {o}_knee"]
ankle_on_knee:
  phrases: [ankle on the knee, sitting with one ankle resting on the other knee, figure four leg cross, foot on the other knee]
  posture: sitting
  side: right
  posecodes: ["{s}_knee_bent"]
  touches: ["{s}_foot {o}_knee"]
conducting:
  phrases: [conducting an orchestra, conducting music with both hands, waving a baton like a conductor, leading the orchestra]
  posecodes: [left_hand_shoulder_height, right_hand_shoulder_height, left_elbow_bent, right_elbow_bent, left_hand_in_front, right_hand_in_front]
taking_photo:
  phrases: [taking a photo, taking a picture with a camera, holding a camera up to the eye, photographing something]
  posecodes: [left_hand_near_face, right_hand_near_face, left_elbow_bent, right_elbow_bent]
  holds: camera
reading_book:
  phrases: [reading a book, reading a book held in both hands, holding a book open in front, looking at a book]
  posecodes: [left_hand_in_front, right_hand_in_front, left_elbow_bent, right_elbow_bent, hands_shoulder_width]
  holds: book
hands_behind_head:
  phrases: [hands behind the head, relaxing with the hands clasped behind the head, fingers laced behind the head, elbows out with the hands behind the head]
  posecodes: [left_elbow_bent, right_elbow_bent]
  touches: [left_hand head, right_hand head]
covering_eyes:
  phrases: [covering the eyes, hands over the eyes, hiding the eyes with the hands, peekaboo with the hands on the eyes]
  posecodes: [left_elbow_bent, right_elbow_bent]
  touches: [left_hand eyes, right_hand eyes]
covering_ears:
  phrases: [covering the ears, hands over the ears, blocking the ears from the noise, holding the hands on the ears]
  posecodes: [left_elbow_bent, right_elbow_bent]
  touches: [left_hand left_ear, right_hand right_ear]
covering_mouth:
  phrases: [covering the mouth, hand over the mouth, gasping with a hand on the mouth, shushing with the hand at the mouth]
  posecodes: ["{s}_elbow_bent"]
  touches: ["{s}_hand mouth"]
facepalm:
  phrases: [facepalm, face in the palm, hand on the face in despair, burying the face in the hand]
  posecodes: ["{s}_elbow_bent"]
  touches: ["{s}_hand face"]
scratching_head:
  phrases: [scratching the head, puzzled and scratching the head, hand scratching the top of the head, rubbing the head in confusion]
  posecodes: ["{s}_elbow_bent", "{o}_arm_down"]
  touches: ["{s}_hand head"]
hand_on_heart:
  phrases: [hand on the heart, pledging allegiance with the hand on the chest, hand over the heart, placing the hand on the chest]
  posecodes: ["{s}_elbow_bent", "{o}_arm_down"]
  touches: ["{s}_hand chest"]
rubbing_belly:
  phrases: [rubbing the belly, hand on the stomach, holding the tummy, patting the belly after a meal]
  posecodes: ["{s}_elbow_bent"]
  touches: ["{s}_hand belly"]
catching_breath:
  phrases: [catching the breath, bent over with the hands on the knees, resting the hands on the knees after running, out of breath leaning on the knees]
  posecodes: [torso_lean_forward, left_knee_bent, right_knee_bent]
  touches: [left_hand left_knee, right_hand right_knee]
touching_toes:
  phrases: [touching the toes, bending down to touch the toes, toe touch with straight legs, reaching down to the feet]
  posecodes: [touching_toes, left_knee_straight, right_knee_straight, torso_lean_forward]
  touches: [left_hand left_foot, right_hand right_foot]
hugging_knees:
  phrases: [hugging the knees, sitting with the arms around the knees, knees pulled up and hugged, clasping the knees to the chest]
  posture: sitting
  posecodes: [left_knee_fully_bent, right_knee_fully_bent]
  touches: [left_hand left_shin, right_hand right_shin]
knee_to_chest:
  phrases: [knee to the chest, pulling one knee up to the chest, hugging one knee to the chest, drawing the knee up to the chest]
  posecodes: ["{o}_foot_on_ground", "{s}_hip_bent"]
  touches: ["{s}_knee chest", "{s}_hand {s}_shin"]
kicking:
  phrases: [kicking, a front kick, kicking a ball forward, kicking the leg out straight]
  posecodes: ["{s}_leg_raised", "{s}_knee_straight", "{s}_foot_forward"]
marching:
  phrases: [marching, marching on the spot, high knees, lifting the knee high while marching]
  posecodes: ["{s}_knee_raised", "{s}_knee_right_angle", "{o}_foot_on_ground"]
jumping_jack:
  phrases: [jumping jack, star jump, arms and legs spread in a star, doing jumping jacks]
  posecodes: [feet_wide_apart, left_hand_above_head, right_hand_above_head]
surrendering:
  phrases: [surrendering, hands up in surrender, giving up with the hands raised, putting the hands up to surrender]
  posecodes: [left_hand_above_head, right_hand_above_head, left_elbow_bent, right_elbow_bent]
flexing:
  phrases: [flexing the muscles, showing off the biceps, a double biceps pose, bodybuilder flexing both arms]
  posecodes: [left_elbow_right_angle, right_elbow_right_angle, left_hand_to_side, right_hand_to_side]
checking_watch:
  phrases: [checking the watch, looking at the wristwatch, glancing at the watch on the wrist, checking the time on the watch]
  side: left
  posecodes: ["{s}_elbow_right_angle", "{s}_hand_at_chest"]
drinking:
  phrases: [drinking from a cup, sipping a drink, drinking from a bottle, taking a sip of coffee]
  posecodes: ["{s}_hand_near_face", "{s}_elbow_bent"]
  holds: cup
holding_cup:
  phrases: [holding a cup, a cup in the hand, holding a mug of coffee, carrying a glass in the hand]
  posecodes: ["{s}_elbow_right_angle", "{o}_arm_down"]
  holds: cup
ball_overhead:
  phrases: [holding a ball over the head, a ball held above the head, lifting a ball overhead with both hands, raising a ball over the head]
  posecodes: [left_hand_above_head, right_hand_above_head, hands_shoulder_width]
  holds: ball
carrying_box:
  phrases: [carrying a box, holding a box in front with both hands, carrying a crate, lifting a box in both arms]
  posecodes: [left_hand_in_front, right_hand_in_front, left_elbow_bent, right_elbow_bent, hands_shoulder_width]
  holds: box
pushing:
  phrases: [pushing something, pushing forward with both hands, shoving with the arms straight out, pushing a heavy door]
  posecodes: [left_arm_forward, right_arm_forward, left_arm_horizontal, right_arm_horizontal]
pulling_rope:
  phrases: [pulling a rope, tug of war, hauling on a rope, pulling something toward oneself]
  posecodes: [left_arm_forward, right_arm_forward, torso_lean_back]
  holds: rope
archery:
  phrases: [drawing a bow, shooting an arrow, archery stance, pulling back a bowstring]
  side: right
  posecodes: ["{o}_arm_sideways", "{o}_elbow_straight", "{s}_elbow_bent", "{s}_hand_near_face"]
  holds: bow
hitchhiking:
  phrases: [hitchhiking, thumbing a ride, thumb out to hitch a ride, asking for a lift with the thumb out]
  posecodes: ["{s}_arm_sideways", "{s}_elbow_straight", "{o}_arm_down"]
stop_gesture:
  phrases: [signalling stop, hand out to say stop, halt gesture with the palm forward, stopping traffic with the hand]
  posecodes: ["{s}_arm_forward", "{s}_arm_horizontal", "{o}_arm_down"]
calling_out:
  phrases: [calling out with the hands cupped around the mouth, shouting through cupped hands, hands around the mouth to yell, calling someone from afar]
  posecodes: [left_elbow_bent, right_elbow_bent]
  touches: [left_hand mouth, right_hand mouth]
shading_eyes:
  phrases: [shading the eyes, looking into the distance with a hand over the eyes, hand shielding the eyes from the sun, peering far away]
  posecodes: ["{s}_elbow_bent"]
  touches: ["{s}_hand forehead"]
at_ease:
  phrases: [standing at ease, hands clasped behind the back, holding the hands behind the back, parade rest]
  posecodes: [left_hand_behind, right_hand_behind]
  touches: [left_hand right_hand]
akimbo:
  phrases: [standing akimbo, hands on the hips, fists on the hips, arms akimbo]
  posecodes: [hands_on_hips]
  touches: [left_hand left_hip, right_hand right_hip]
tying_shoe:
  phrases: [tying a shoe, tying the shoelaces, kneeling to tie a shoe, bending down to tie the laces]
  posture: kneeling
  side: right
  posecodes: ["{s}_knee_on_ground", "{o}_foot_on_ground", "{o}_knee_bent"]
  touches: ["left_hand {o}_foot", "right_hand {o}_foot"]
sleeping_on_side:
  phrases: [sleeping on the side, lying on the side with the head on the hand, napping on one side, resting the head on the arm]
  posture: lying
  side: right
  posecodes: ["lying_on_{s}_side"]
  touches: ["{s}_hand head"]
sunbathing:
  phrases: [sunbathing, lying back with the hands behind the head, relaxing on the back with the hands under the head, lounging in the sun]
  posture: lying
  posecodes: [lying_on_back]
  touches: [left_hand head, right_hand head]
rock_climbing:
  phrases: [climbing, reaching up as if climbing a ladder, climbing with one hand up, clambering upward]
  posecodes: ["{s}_arm_raised", "{o}_elbow_bent", "{o}_knee_raised"]
hand_on_shoulder:
  phrases: [hand on the shoulder, rubbing a sore shoulder, massaging the shoulder, holding the other shoulder]
  posecodes: ["{s}_hand_across"]
  touches: ["{s}_hand {o}_shoulder"]
holding_elbow:
  phrases: [holding the other elbow, one hand cupping the elbow, gripping the elbow across the body, hand holding the opposite elbow]
  posecodes: ["{s}_hand_across"]
  touches: ["{s}_hand {o}_elbow"]
clapping:
  phrases: [clapping, applauding, clapping the hands in front, a round of applause]
  posecodes: [hands_together, left_hand_at_chest, right_hand_at_chest]
  touches: [left_hand right_hand]
hand_on_neck:
  phrases: [hand on the neck, rubbing the back of the neck, holding the neck, massaging a stiff neck]
  posecodes: ["{s}_elbow_bent"]
  touches: ["{s}_hand neck"]
hand_on_back:
  phrases: [hand on the lower back, holding the aching back, hand pressed to the back, supporting the back with the hand]
  posecodes: ["{s}_hand_behind"]
  touches: ["{s}_hand lower_back"]
hand_on_thigh:
  phrases: [hand resting on the thigh, hand on the leg, palm on the thigh, slapping the thigh]
  touches: ["{s}_hand {s}_thigh"]
hand_on_shin:
  phrases: [hand on the shin, reaching down to the shin, holding the lower leg, touching the shin]
  posecodes: ["{s}_knee_bent"]
  touches: ["{s}_hand {s}_shin"]
holding_foot:
  phrases: [holding the foot, grabbing the foot behind, quad stretch holding the ankle, pulling the foot up behind]
  posecodes: ["{s}_knee_fully_bent", "{o}_foot_on_ground"]
  touches: ["{s}_hand {s}_foot"]
