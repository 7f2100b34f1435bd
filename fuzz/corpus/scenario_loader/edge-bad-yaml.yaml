name: "unterminated
robot: [1, 2
