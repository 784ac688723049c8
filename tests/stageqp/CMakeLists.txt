belay_add_test(test_stageqp
  SOURCES
    test_stage_qp.cpp
    test_dense.cpp
    test_riccati.cpp
    test_small_gemm.cpp
    test_gmres.cpp
    test_backward_error.cpp
    test_build_target.cpp
    test_stage_threads.cpp
  LIBS belay::stageqp)
# Its own executable: it replaces global operator new and malloc with counting ones. Not in a
# sanitizer build: AddressSanitizer owns operator new there too, and memory that its own new
# handed out (Catch's registrations) reaches the replaced delete (alloc-dealloc-mismatch).
if(NOT CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  belay_add_test(test_stageqp_alloc
    SOURCES test_no_alloc.cpp
    LIBS belay::stageqp)
endif()
# make_cart_dt: the cart-pole structure that bench_stageqp measures.
# small_gemm.hpp: stageqp's internal products, tested on their own.
if(TARGET test_stageqp)
  target_include_directories(test_stageqp PRIVATE ${PROJECT_SOURCE_DIR}/benchmarks/stageqp
                             ${PROJECT_SOURCE_DIR}/core/stageqp/src)
  get_target_property(_stageqp_defs belay_stageqp COMPILE_DEFINITIONS)
  if(_stageqp_defs MATCHES "BELAY_HAVE_LIBXSMM")
    target_compile_definitions(test_stageqp PRIVATE BELAY_TEST_EXPECT_LIBXSMM)
  endif()
  get_property(_stageqp_build GLOBAL PROPERTY BELAY_STAGEQP_BUILD)
  target_compile_definitions(test_stageqp PRIVATE BELAY_TEST_STAGEQP_BUILD="${_stageqp_build}")
  # With core/stageqp's x86-64-v3 build beside the portable one, the loader takes it on this CPU
  # (if it is of that level): the whole executable once more against the portable build.
  if(TARGET belay_stageqp_x86_64_v3)
    target_compile_definitions(test_stageqp PRIVATE BELAY_TEST_STAGEQP_HWCAPS)
    add_test(NAME test_stageqp_portable COMMAND test_stageqp)
    set_tests_properties(test_stageqp_portable PROPERTIES
      ENVIRONMENT "GLIBC_TUNABLES=glibc.cpu.hwcaps=-AVX2" TIMEOUT 600)
  endif()
endif()
