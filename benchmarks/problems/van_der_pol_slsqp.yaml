# B2 Van der Pol solved by NLopt's SLSQP (dense, quasi-Newton) instead of Ipopt. `options: ~`
# drops the base's Ipopt options (a base's map would otherwise merge into this one).
base: van_der_pol.yaml
solver: {plugin: nlopt, options: ~}
