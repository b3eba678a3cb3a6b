time: {dt: 0.01, duration: 0.1}
parameters: {gamma: 1, R: 0.5}
leader: {input: ["0", "0"]}
followers:
  - {name: a, start: [1, 0], offset: [1, 0]}
  - {name: b, start: [-1, 0], offset: [-1, 0]}
graph: {edges: [{from: L, to: a}, {from: a, to: b, weight: 0.5}]}
