# Numbers the project's Gen3 + 2F-85-like URDF is generated from (worlds/urdf.py).
# A trimmed copy of ../shared/spec/gen3.yaml; every section names its source.
# Units: m, rad, kg, kg*m^2, N, s. rpy is URDF fixed-axis roll-pitch-yaw.
# Angles written as "pi", "pi/2", "-pi/2" are exact (the sources round them to 3.1416 / 1.5708).

links:
  source: "Kinovarobotics/ros2_kortex gen3_macro.xacro (7dof, vision); bracelet: ros_kortex GEN3-7DOF-VISION_ARM_URDF_V12.urdf (the 'recommended' set: the macros' copy has a sign slip)"
  base_link:              {mass: 1.697,  com: [-0.000648, -0.000166, 0.084487], inertia: [0.004622, 9.0e-06, 6.0e-05, 0.004495, 9.0e-06, 0.002079]}
  shoulder_link:          {mass: 1.3773, com: [-2.3e-05, -0.010364, -0.07336],  inertia: [0.00457, 1.0e-06, 2.0e-06, 0.004831, 0.000448, 0.001409]}
  half_arm_1_link:        {mass: 1.1636, com: [-4.4e-05, -0.09958, -0.013278],  inertia: [0.011088, 5.0e-06, 0.0, 0.001072, -0.000691, 0.011255]}
  half_arm_2_link:        {mass: 1.1636, com: [-4.4e-05, -0.006641, -0.117892], inertia: [0.010932, 0.0, -7.0e-06, 0.011127, 0.000606, 0.001043]}
  forearm_link:           {mass: 0.9302, com: [-1.8e-05, -0.075478, -0.015006], inertia: [0.008147, -1.0e-06, 0.0, 0.000631, -0.0005, 0.008316]}
  spherical_wrist_1_link: {mass: 0.6781, com: [1.0e-06, -0.009432, -0.063883],  inertia: [0.001596, 0.0, 0.0, 0.001607, 0.000256, 0.000399]}
  spherical_wrist_2_link: {mass: 0.6781, com: [1.0e-06, -0.045483, -0.00965],   inertia: [0.001641, 0.0, 0.0, 0.00041, -0.000278, 0.001641]}
  bracelet_link:          {mass: 0.5006, com: [-0.000281, -0.011402, -0.029798], inertia: [0.000587, 3.0e-06, 3.0e-06, 0.000369, 0.000118, 0.000609]}
  # inertia order: [ixx, ixy, ixz, iyy, iyz, izz] about the COM, axes of the link frame

collision_boxes:
  source: "axis-aligned bounding boxes of the ros_kortex Gen3 7dof meshes, in each link frame (gen3.yaml collision_primitive_hints)"
  base_link:              {min: [-0.0461, -0.0460, 0.0],     max: [0.0464, 0.0462, 0.1708]}
  shoulder_link:          {min: [-0.0464, -0.0487, -0.1744], max: [0.0464, 0.0461, -0.0024]}
  half_arm_1_link:        {min: [-0.0460, -0.2248, -0.0554], max: [0.0460, 0.0460, 0.0396]}
  half_arm_2_link:        {min: [-0.0460, -0.0490, -0.2564], max: [0.0460, 0.0460, -0.0024]}
  forearm_link:           {min: [-0.0460, -0.2209, -0.0559], max: [0.0460, 0.0460, 0.0286]}
  spherical_wrist_1_link: {min: [-0.0350, -0.0530, -0.1410], max: [0.0350, 0.0350, -0.0025]}
  spherical_wrist_2_link: {min: [-0.0350, -0.1184, -0.0533], max: [0.0350, 0.0351, 0.0348]}
  bracelet_link:          {min: [-0.0455, -0.0747, -0.0644], max: [0.0455, 0.0375, -0.0025]}
  shell_radius: {large: 0.046, small: 0.035, bracelet: 0.0375}

joints:
  source: "ros2_kortex gen3_macro.xacro (7dof); identical in ros_kortex and the V12 URDF. Effort 39 / 9 Nm, velocity 80 / 70 deg/s"
  joint_1: {type: continuous, parent: base_link,              child: shoulder_link,          xyz: [0, 0, 0.15643],             rpy: [pi, 0, 0],    effort: 39, velocity: 1.3963}
  joint_2: {type: revolute,   parent: shoulder_link,          child: half_arm_1_link,        xyz: [0, 0.005375, -0.12838],     rpy: [pi/2, 0, 0],  effort: 39, velocity: 1.3963, lower: -2.24, upper: 2.24}
  joint_3: {type: continuous, parent: half_arm_1_link,        child: half_arm_2_link,        xyz: [0, -0.21038, -0.006375],    rpy: [-pi/2, 0, 0], effort: 39, velocity: 1.3963}
  joint_4: {type: revolute,   parent: half_arm_2_link,        child: forearm_link,           xyz: [0, 0.006375, -0.21038],     rpy: [pi/2, 0, 0],  effort: 39, velocity: 1.3963, lower: -2.57, upper: 2.57}
  joint_5: {type: continuous, parent: forearm_link,           child: spherical_wrist_1_link, xyz: [0, -0.20843, -0.006375],    rpy: [-pi/2, 0, 0], effort: 9,  velocity: 1.2218}
  joint_6: {type: revolute,   parent: spherical_wrist_1_link, child: spherical_wrist_2_link, xyz: [0, 0.00017505, -0.10593],  rpy: [pi/2, 0, 0],  effort: 9,  velocity: 1.2218, lower: -2.09, upper: 2.09}
  joint_7: {type: continuous, parent: spherical_wrist_2_link, child: bracelet_link,          xyz: [0, -0.10593, -0.00017505], rpy: [-pi/2, 0, 0], effort: 9,  velocity: 1.2218}
  end_effector: {parent: bracelet_link, child: end_effector_link, xyz: [0, 0, -0.061525], rpy: [pi, 0, 0]}

vision_module:
  source: "ros2_kortex gen3_macro.xacro (vision=true); parent end_effector_link; optical frames (z forward)"
  camera_link:        {xyz: [0, 0.05639, -0.00305], rpy: [pi, pi, 0]}
  camera_color_frame: {xyz: [0, 0.05639, -0.00305], rpy: [pi, pi, 0]}
  camera_depth_frame: {xyz: [0.0275, 0.066, -0.00305], rpy: [pi, pi, 0]}

gripper:
  source: "Robotiq 2F-85 datasheet (stroke 85 mm, grip force 20-235 N, closing speed 20-150 mm/s, ~0.9 kg); pad 22 x 37.5 mm and pad height from the ros_kortex / PickNik models; tool frame 0.120 m from Kinova"
  tool_frame_z: 0.120
  stroke: 0.085
  grip_force: [20.0, 235.0]
  closing_speed: [0.020, 0.150]     # m/s of the opening (each finger moves at half)
  base_mass: 0.66320197             # PickNik 2F-85 base_link
  base_com: [0.0, 2.274e-05, 0.03232288]
  base_inertia: [5.1617816e-04, 2.936e-08, 0.0, 5.8802208e-04, -3.2296e-07, 3.9462776e-04]
  finger_mass: 0.12                 # knuckle + finger + inner knuckle + tip of the PickNik model, rounded
  pad: {width: 0.022, length: 0.0375, thickness: 0.00635, centre_z: 0.1303}   # centre height above the flange, open
  pad_friction: 1.2
  body_friction: 0.5
