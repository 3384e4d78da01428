# The paper's payload motion with no restraint: the suited astronaut, feet free, moves the
# 1201.4 kg Spartan payload's centre of mass (held at the hand) on a circle in 20 s, in
# microgravity. Nothing holds the body, so the whole body's momentum stays zero and its centre
# of mass (1317.38 kg with the payload) stays put: the payload covers only
# 115.98 / 1317.38 = 8.8 % of the hand's motion relative to the body, the body the rest. The
# world circle is therefore 0.075 m x 0.08804 = 0.0066 m, which is the paper's 0.075 m circle
# relative to the body's centre of mass. Compare with tasks/spartan_circle.yaml (feet
# restrained): docs/src/free-floating.md.
robot: ../robots/astronaut_emu.urdf
capacity: ../robots/astronaut_emu.crew.yaml
base: free                        # no foot restraint: the root link floats
end_effector: hand_com
gravity: [0, 0, 0]
duration: 20
rate: 100
initial: { ankle: 21 deg, knee: 47 deg, hip: -52 deg, shoulder: 44 deg, elbow: 130 deg, wrist: -28 deg }
path:
  kind: circle
  radius: 0.0066                  # m, in the world (module comment)
  period: 20
  plane: xy
  direction: ccw
task_space: [x, y]
redundancy: { method: min-norm }
