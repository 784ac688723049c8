# The model steps each interval on the configuration's Lie group (q (+) h (v + h a / 2)) instead
# of RK4 on the raw quaternion: the quaternion stays unit, and no quaternion box can become
# active (multiple shooting only).
model: {options: {integration: lie_group}}
