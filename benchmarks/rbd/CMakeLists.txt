add_executable(bench_rbd bench_rbd.cpp)
target_link_libraries(bench_rbd PRIVATE belay::rbd belay::sym belay_warnings)
target_compile_definitions(bench_rbd PRIVATE
  BELAY_ROPE_BIPED_URDF="${CMAKE_CURRENT_SOURCE_DIR}/../../models/rope_biped/urdf/rope_biped.urdf")

add_executable(bench_rope_biped_id bench_rope_biped_id.cpp)
target_link_libraries(bench_rope_biped_id PRIVATE belay::rbd belay::sym belay_warnings)
target_compile_definitions(bench_rope_biped_id PRIVATE
  BELAY_ROPE_BIPED_URDF="${CMAKE_CURRENT_SOURCE_DIR}/../../models/rope_biped/urdf/rope_biped.urdf")
