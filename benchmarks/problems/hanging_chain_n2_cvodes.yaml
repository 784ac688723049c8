# B4 (n = 2, nx = 15) with CVODES instead of RK4 (see van_der_pol_cvodes.yaml for the options).
base: hanging_chain_n2.yaml
integrator: {plugin: cvodes, options: null}
