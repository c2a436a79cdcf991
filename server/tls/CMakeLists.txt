# OpenSSL's process lifetime under gRPC (see openssl_lifetime.h).
find_package(OpenSSL REQUIRED)

add_library(sam_tls STATIC openssl_lifetime.cpp)
target_include_directories(sam_tls PUBLIC ${SAM_SOURCE_ROOT})
target_link_libraries(sam_tls PRIVATE OpenSSL::SSL OpenSSL::Crypto)
set_target_properties(sam_tls PROPERTIES POSITION_INDEPENDENT_CODE ON)
