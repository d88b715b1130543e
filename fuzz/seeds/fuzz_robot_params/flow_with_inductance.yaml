{chassis_mass: 1.13, chassis_pitch_inertia: 0.0041, chassis_yaw_inertia: 0.00018,
 chassis_roll_inertia: 0.004, com_height: 0.07, wheel_mass: 0.03, wheel_inertia: 0.000039,
 wheel_radius: 0.051, wheel_track: 0.2, motor_torque_constant: 0.006123,
 motor_back_emf_constant: 0.006087, motor_resistance: 3, gravity: 9.81, motor_inductance: 0.001}
