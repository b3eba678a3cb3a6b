time: {dt: 1, duration: 1}
leader: {input: ["0", "0"]}
followers: []
graph: {type: chain}
