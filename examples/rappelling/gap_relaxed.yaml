# gap_improved.yaml without its gap rows: the feet may stand anywhere on the wall. Its solution
# (it descends through where the gap is) is the warm start of gap_improved.yaml, which then
# moves the stance nodes out of the gap and crosses it in a flight phase; started from the
# guess of docs/rope_biped.md §6.4 instead, gap_improved.yaml stops at the gap's upper edge
# (docs/rappelling.md):
#   belay solve gap_relaxed.yaml -o out/gap_relaxed
#   belay solve gap_improved.yaml --warm-start out/gap_relaxed/result.json -o out/gap
base: gap_improved.yaml
terms:
  left_on_wall: {options: {surface: plane, gap: null}}
  right_on_wall: {options: {surface: plane, gap: null}}
