time: {dt: 0.01, duration: 1}
parameters: {gamma: 1, R: 0.5}
leader: {input: ["4444444444444444444444444444444444444444444444444444440", "0"]}
followers:
  - {name: a, start: [5,20], offset: [4, 0], radius: 0.1}
  - {name: b, start: [0, 1], offset: [-1, 5]}
  - {name: c, start: [2, 2], offset: [0, 2]}
graph:
  edges: [[L, a], [a, b], [b, c]]
