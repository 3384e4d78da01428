# The paper's task (as tasks/spartan_circle.yaml: the suited astronaut moves the 1201.4 kg Spartan
# payload around a circle of radius 0.075 m in 20 s, feet restrained, microgravity), with the
# efforts checked against the crew's strengths: the paper's Table 3 references, mapped onto the
# URDF's signs in the crew file (hip and ankle from Anderson et al. 2007).
robot: ../robots/astronaut_emu.urdf
end_effector: hand_com            # the hand's centre of mass, where the payload is held
gravity: [0, 0, 0]                # microgravity
duration: 20                      # s
rate: 100                         # samples per second
initial: { ankle: 21 deg, knee: 47 deg, hip: -52 deg, shoulder: 44 deg, elbow: 130 deg, wrist: -28 deg }   # Table 1
path:
  kind: circle                    # Eqs. 1-4: theta = pi + omega t, centre r along +x
  radius: 0.075
  period: 20
  plane: xy
  direction: ccw
task_space: [x, y]                # the paper constrains the hand's planar position
redundancy: { method: min-norm }  # Eq. 15 with phi = 0
capacity: ../robots/astronaut_emu.crew.yaml   # per joint [lower, upper] N m
