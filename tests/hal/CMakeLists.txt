untangle_add_suite(hal_tests
  SOURCES test_crc32.cpp test_cobs.cpp test_quantise.cpp test_codec.cpp test_codec_properties.cpp test_receiver.cpp
          test_protocol_doc.cpp
  LIBS untangle::hal)
# The protocol document that test_protocol_doc.cpp checks against the codec's constants.
target_compile_definitions(hal_tests PRIVATE UNTANGLE_LINK_PROTOCOL_MD="${PROJECT_SOURCE_DIR}/hal/LINK_PROTOCOL.md")
