--set time.duration=1e300
time: {dt: 0.01, duration: 1}
parameters: {gamma: 1, R: 0.5}
leader: {input: ["0", "0"]}
followers:
  - {name: a, start: [0, 0], offset: [1, 0], radius: 0.1}
  - {name: b, start: [1, 1], offset: [-1, 0]}
  - {name: c, start: [2, 2], offset: [0, 1]}
graph:
  edges: [[L, a], [a, b], [b, c]]
