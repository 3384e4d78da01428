# The envelope task (tasks/spartan_circle_envelope.yaml: the paper's circle from inside every
# joint range, against the crew's strength) with the payload given in the task, so that a sweep
# can vary its mass: a uniform 1.0 x 0.8 x 0.9 m box in place of the URDF's payload link, its
# inertia m/12 (b^2 + c^2)... growing with the mass, 1201.4 kg as the paper's Spartan.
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
payload: { link: payload, mass: 1201.4, box: [1.0 m, 0.8 m, 0.9 m] }
# The paper's idealisation puts the payload's centre of mass at the hand's, so its box overlaps
# the body by construction (tasks/spartan_circle.yaml reports the penetrations). This task is
# the strength and range envelope, so the clearance check is waived, and its verdict says so.
clearance: off
