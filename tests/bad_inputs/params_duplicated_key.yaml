# wheel_radius given twice
wheel_radius: 0.051
com_height: 0.07
wheel_track: 0.2
wheel_radius: 0.5
