untangle_add_suite(hal_tests
  SOURCES test_crc32.cpp test_cobs.cpp test_quantise.cpp test_codec.cpp test_codec_properties.cpp test_receiver.cpp
  LIBS hal)
