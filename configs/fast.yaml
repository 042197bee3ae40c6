# A quick preset for previews and tests: fewer candidates and iterations.
candidates: 8
top_k: 2
stages:
  - {name: place, iters: 30, lr: 0.05, vertices: 400}
  - {name: pose, iters: 40, lr: 0.025, vertices: 1000, keep: 4, hands: fingertips}
  - {name: refine, iters: 10, lr: 0.01, anneal: 0.3, vertices: 3000, hands: true}
