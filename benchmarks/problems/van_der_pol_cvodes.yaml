# B2 with CVODES instead of RK4: the same problem, each interval (and the running cost, an extra
# quadrature state) integrated by BDF with exact forward sensitivities. `options: null` drops the
# base's rk4 options (cvodes defaults: bdf, reltol = abstol = 1e-10, hessian exact); change them
# with e.g. --set integrator.options.hessian=limited_memory.
base: van_der_pol.yaml
integrator: {plugin: cvodes, options: null}
