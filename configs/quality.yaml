# More candidates and iterations when time matters less (about 4x the default's work).
candidates: 32
top_k: 5
physics: true        # re-rank the final candidates by a MuJoCo stability check (interact.physics)
stages:
  - {name: place, iters: 80, lr: 0.04, vertices: 800}
  - {name: pose, iters: 120, lr: 0.02, vertices: 2000, keep: 8, hands: fingertips}
  - {name: refine, iters: 60, lr: 0.01, anneal: 0.3, vertices: null, hands: true}
