# B2 Van der Pol solved by NLopt's AUGLAG (augmented Lagrangian, LBFGS subproblems).
base: van_der_pol_slsqp.yaml
solver: {options: {algorithm: auglag, local: lbfgs}}
