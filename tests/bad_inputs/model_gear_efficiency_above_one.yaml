# a gear efficiency above 1 (it is a fraction, docs/actuator.md)
chassis_mass: 1.13                  # M_p, kg
chassis_pitch_inertia: 0.0041       # I_p, kg m^2, about the COM, about the axle axis a2
chassis_yaw_inertia: 0.00018        # I_pdel, kg m^2, about the COM, about the chassis up axis
chassis_roll_inertia: 0.004         # (not in the paper: assumed), kg m^2, about the forward axis
com_height: 0.07                    # l, m, axle to chassis COM
wheel_mass: 0.03                    # M_w, kg, each wheel
wheel_inertia: 0.000039             # I_w, kg m^2, spin inertia of one wheel (diametral I_w/2)
wheel_radius: 0.051 # r, m
wheel_track: 0.2                    # D, m, distance between the wheel centres
motor_torque_constant: 0.006123     # k_m, N m/A
motor_back_emf_constant: 0.006087   # k_e, V s/rad
motor_resistance: 3                 # R, ohm
gravity: 9.81                       # g, m/s^2
gear_ratio: 10                      # N
gear_efficiency: 1.2                # eta, must be in (0, 1]
