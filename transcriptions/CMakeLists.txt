# transcriptions/: turning an ocp::Problem into an nlp::StagedProblem (ocp::Transcription).
add_subdirectory(common)
add_subdirectory(multiple_shooting)
add_subdirectory(trapezoidal)
add_subdirectory(direct_collocation)
