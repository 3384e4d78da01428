# The paper's circle with a lighter payload: 300 kg in a 1.0 x 0.8 x 0.9 m box in place of the
# 1201.4 kg Spartan payload the URDF holds. The task's payload replaces the inertial of the
# URDF's `payload` link; its inertia is the uniform box's, m/12 (b^2 + c^2) and so on.
robot: ../robots/astronaut_emu.urdf
capacity: ../robots/astronaut_emu.crew.yaml   # the paper's Table 3 strengths, Anderson et al. 2007 for hip and ankle
end_effector: hand_com            # the hand's centre of mass, where the payload is held
gravity: [0, 0, 0]                # microgravity
duration: 20                      # s
rate: 100                         # samples per second
initial: { ankle: 21 deg, knee: 47 deg, hip: -52 deg, shoulder: 44 deg, elbow: 130 deg, wrist: -28 deg }   # Table 1
path:
  kind: circle
  radius: 0.075
  period: 20
  plane: xy
  direction: ccw
task_space: [x, y]
redundancy: { method: min-norm }
payload:
  link: payload                   # the URDF's payload link (at the hand's centre of mass)
  mass: 300                       # kg
  box: [1.0 m, 0.8 m, 0.9 m]      # sides along the payload link's x, y, z
