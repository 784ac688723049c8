# terms: cost and constraint term plugins.
add_subdirectory(generic)
