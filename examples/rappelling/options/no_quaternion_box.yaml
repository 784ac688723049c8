# No [-1, 1] boxes on the quaternion components (the model's URDF bounds, +-1.01, remain).
terms:
  quaternion_box: null
