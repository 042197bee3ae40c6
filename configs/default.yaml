# The default optimisation preset (`interact optimise --config default`).
# Coarse to fine: placement on 600 surface vertices, then all candidates posed on 1,500 (all
# joints, the fingers too when fingertips must touch), then the 6 best refined on 4,000 (the
# learning rate decaying to 30%, so the bodies settle rather than stop mid-bounce); every
# survivor is then verified on the full mesh.
candidates: 16
top_k: 3
seed: 0
penetration_margin: 0.004
threads: 1            # torch CPU threads while solving; the many small ops run fastest on one
processes: 2          # the joint and pose terms on a second core (Linux CPU); the same bodies as 1
alignment_copies: 2   # noisy copies the wordless pose encoder is averaged over (per iteration)
stages:
  - {name: place, iters: 40, lr: 0.04, vertices: 600, params: [transl, orient, body_pose]}
  - {name: pose, iters: 60, lr: 0.02, vertices: 1500, params: [transl, orient, body_pose], keep: 6, hands: fingertips}
  - {name: refine, iters: 30, lr: 0.01, anneal: 0.3, vertices: 4000, params: [transl, orient, body_pose], hands: true}
weights: {contact: 60.0, palm: 20.0, on_surface: 400.0, penetration: 3000.0, floating: 300.0, gravity: 1.0, balance: 20.0, upright: 50.0,
          limits: 30.0, pose_reg: 0.1, prior: 0.03, text: 3.0, alignment: 0.5, hand_reg: 0.5,
          self_penetration: 1000.0}
