# Kinematics and inverse dynamics at rho/|rho| (the ODE still integrates the raw quaternion).
model: {options: {normalize_quaternion: true}}
