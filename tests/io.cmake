hfe_add_test(test_pbrt_lexer SOURCES test_pbrt_lexer.cpp LIBS hfembree_io)
