# The paper's circle (tasks/spartan_circle.yaml) from a posture inside every joint range (elbow
# 120 deg, wrist -20 deg) and judged against the crew's strength: the task the README's sweep
# envelope varies (path.period, path.radius), and whose boundary `sweep --find` bisects.
robot: ../robots/astronaut_emu.urdf
end_effector: hand_com
gravity: [0, 0, 0]
duration: 20
rate: 100
initial: { ankle: 21 deg, knee: 47 deg, hip: -52 deg, shoulder: 44 deg, elbow: 120 deg, wrist: -20 deg }
path: { kind: circle, radius: 0.075, period: 20, plane: xy, direction: ccw }
task_space: [x, y]
redundancy: { method: min-norm }
capacity: ../robots/astronaut_emu.crew.yaml
# The paper's idealisation puts the payload's centre of mass at the hand's, so its box overlaps
# the body by construction (tasks/spartan_circle.yaml reports the penetrations). This task is
# the strength and range envelope, so the clearance check is waived, and its verdict says so.
clearance: off
