# MUMPS's workspace: its own estimate plus 20 % (Ipopt's default is plus 1000 %). Ipopt allocates
# and clears that workspace at every factorization; at 1000 % the page faults on it cost about a
# fifth of the jump's wall time (18 s of system time of 86 s). The iterates do not change: if 20 %
# is ever too little, Ipopt raises it and factorizes again.
solver:
  options: {mumps_mem_percent: 20}
