#include "tests/robot_bridge/robots/unauthorized_gateway.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/ssl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <cstdint>
#include <cstring>
#include <stdexcept>

namespace sam::bridge::testing {

namespace {

// HTTP/2 (RFC 9113) frame types and flags this server reads or writes.
constexpr std::uint8_t kData = 0x0, kHeaders = 0x1, kSettings = 0x4, kPing = 0x6, kGoAway = 0x7, kContinuation = 0x9;
constexpr std::uint8_t kAck = 0x1, kEndStream = 0x1, kEndHeaders = 0x4;
constexpr char kClientPreface[] = "PRI * HTTP/2.0\r\n\r\nSM\r\n\r\n";

// ":status: 401" and "content-type: text/plain; charset=utf-8", each a literal header field
// without indexing whose name is the HPACK static table's (RFC 7541: index 8 and 31).
std::string UnauthorizedHeaderBlock() {
  std::string block;
  block += '\x08';
  block += '\x03';
  block += "401";
  const std::string content_type = "text/plain; charset=utf-8";
  block += '\x0f';
  block += '\x10';
  block += static_cast<char>(content_type.size());
  block += content_type;
  return block;
}

std::string Frame(std::uint8_t type, std::uint8_t flags, std::uint32_t stream_id, const std::string& payload) {
  std::string frame(9, '\0');
  const std::uint32_t length = static_cast<std::uint32_t>(payload.size());
  frame[0] = static_cast<char>(length >> 16);
  frame[1] = static_cast<char>(length >> 8);
  frame[2] = static_cast<char>(length);
  frame[3] = static_cast<char>(type);
  frame[4] = static_cast<char>(flags);
  for (int k = 0; k < 4; ++k) frame[5 + k] = static_cast<char>(stream_id >> (24 - 8 * k));
  return frame + payload;
}

bool ReadExactly(SSL* ssl, char* out, std::size_t size) {
  std::size_t read = 0;
  while (read < size) {
    const int got = SSL_read(ssl, out + read, static_cast<int>(size - read));
    if (got <= 0) return false;
    read += static_cast<std::size_t>(got);
  }
  return true;
}

bool WriteAll(SSL* ssl, const std::string& bytes) {
  return SSL_write(ssl, bytes.data(), static_cast<int>(bytes.size())) == static_cast<int>(bytes.size());
}

int SelectH2(SSL*, const unsigned char** out, unsigned char* out_size, const unsigned char* offered,
             unsigned int offered_size, void*) {
  static const unsigned char kH2[] = {2, 'h', '2'};
  unsigned char* selected = nullptr;
  if (SSL_select_next_proto(&selected, out_size, kH2, sizeof(kH2), offered, offered_size) != OPENSSL_NPN_NEGOTIATED) {
    return SSL_TLSEXT_ERR_ALERT_FATAL;
  }
  *out = selected;
  return SSL_TLSEXT_ERR_OK;
}

}  // namespace

struct UnauthorizedGateway::Tls {
  SSL_CTX* context = nullptr;
  ~Tls() { SSL_CTX_free(context); }
};

UnauthorizedGateway::UnauthorizedGateway(const CertificateAndKey& tls) : tls_(std::make_unique<Tls>()) {
  tls_->context = SSL_CTX_new(TLS_server_method());
  BIO* cert_bio = BIO_new_mem_buf(tls.cert_pem.data(), static_cast<int>(tls.cert_pem.size()));
  BIO* key_bio = BIO_new_mem_buf(tls.key_pem.data(), static_cast<int>(tls.key_pem.size()));
  X509* cert = PEM_read_bio_X509(cert_bio, nullptr, nullptr, nullptr);
  EVP_PKEY* key = PEM_read_bio_PrivateKey(key_bio, nullptr, nullptr, nullptr);
  const bool loaded = tls_->context != nullptr && cert != nullptr && key != nullptr &&
                      SSL_CTX_use_certificate(tls_->context, cert) == 1 &&
                      SSL_CTX_use_PrivateKey(tls_->context, key) == 1;
  X509_free(cert);
  EVP_PKEY_free(key);
  BIO_free(cert_bio);
  BIO_free(key_bio);
  if (!loaded) throw std::runtime_error("the 401 gateway could not load its certificate and key");
  SSL_CTX_set_alpn_select_cb(tls_->context, SelectH2, nullptr);

  listen_fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t size = sizeof(address);
  if (listen_fd_ < 0 || ::bind(listen_fd_, reinterpret_cast<sockaddr*>(&address), size) != 0 ||
      ::listen(listen_fd_, 8) != 0 || ::getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&address), &size) != 0) {
    if (listen_fd_ >= 0) ::close(listen_fd_);
    throw std::runtime_error(std::string("the 401 gateway cannot listen on 127.0.0.1: ") + std::strerror(errno));
  }
  port_ = ntohs(address.sin_port);
  acceptor_ = std::thread([this] { Accept(); });
}

UnauthorizedGateway::~UnauthorizedGateway() {
  closing_ = true;
  ::shutdown(listen_fd_, SHUT_RDWR);  // ends the acceptor's accept()
  acceptor_.join();
  {
    std::lock_guard lock(connections_mutex_);
    for (int fd : connection_fds_) ::shutdown(fd, SHUT_RDWR);
  }
  for (std::thread& connection : connections_) connection.join();
  for (int fd : connection_fds_) ::close(fd);
  ::close(listen_fd_);
}

void UnauthorizedGateway::Accept() {
  while (!closing_) {
    const int fd = ::accept(listen_fd_, nullptr, nullptr);
    if (fd < 0) return;
    std::lock_guard lock(connections_mutex_);
    connection_fds_.push_back(fd);
    connections_.emplace_back([this, fd] { Serve(fd); });
  }
}

void UnauthorizedGateway::Serve(int connection_fd) {
  SSL* ssl = SSL_new(tls_->context);
  SSL_set_fd(ssl, connection_fd);
  std::array<char, sizeof(kClientPreface) - 1> preface{};
  if (SSL_accept(ssl) == 1 && ReadExactly(ssl, preface.data(), preface.size()) &&
      std::memcmp(preface.data(), kClientPreface, preface.size()) == 0 && WriteAll(ssl, Frame(kSettings, 0, 0, ""))) {
    std::array<char, 9> header{};
    while (ReadExactly(ssl, header.data(), header.size())) {
      const auto byte = [&](int k) { return static_cast<std::uint32_t>(static_cast<unsigned char>(header[k])); };
      const std::uint32_t length = byte(0) << 16 | byte(1) << 8 | byte(2);
      const std::uint8_t type = static_cast<std::uint8_t>(byte(3));
      const std::uint8_t flags = static_cast<std::uint8_t>(byte(4));
      const std::uint32_t stream_id = (byte(5) & 0x7f) << 24 | byte(6) << 16 | byte(7) << 8 | byte(8);
      std::string payload(length, '\0');
      if (!ReadExactly(ssl, payload.data(), length)) break;
      bool ok = true;
      if (type == kSettings && !(flags & kAck)) {
        ok = WriteAll(ssl, Frame(kSettings, kAck, 0, ""));
      } else if (type == kPing && !(flags & kAck)) {
        ok = WriteAll(ssl, Frame(kPing, kAck, 0, payload));
      } else if ((type == kHeaders || type == kContinuation) && (flags & kEndHeaders)) {
        // The request's headers are complete: answered before its body, whatever it asks for.
        ok = WriteAll(ssl, Frame(kHeaders, kEndHeaders, stream_id, UnauthorizedHeaderBlock()) +
                               Frame(kData, kEndStream, stream_id, "401 Unauthorized\n"));
        ++requests_answered_;
      } else if (type == kGoAway) {
        break;
      }
      if (!ok) break;
    }
  }
  SSL_shutdown(ssl);
  SSL_free(ssl);  // the socket is closed by the destructor, after every connection's thread ended
}

}  // namespace sam::bridge::testing
