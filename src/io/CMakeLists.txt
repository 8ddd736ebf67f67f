# hfembree_io: file formats around the core (pbrt scene syntax and heightfields, images, SRTM, raw).
add_library(hfembree_io
  pbrt_lexer.cpp)
add_library(hfembree::hfembree_io ALIAS hfembree_io)
target_link_libraries(hfembree_io PUBLIC hfembree)
target_compile_options(hfembree_io PRIVATE -Wall -Wextra)
set_target_properties(hfembree_io PROPERTIES POSITION_INDEPENDENT_CODE ON)
