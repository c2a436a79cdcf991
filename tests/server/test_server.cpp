#include "tests/server/test_server.h"

#include <grpcpp/generic/generic_stub.h>

namespace sam::testing {

namespace {

grpc::ByteBuffer ToBuffer(const std::string& bytes) {
  grpc::Slice slice(bytes);
  return grpc::ByteBuffer(&slice, 1);
}

std::string FromBuffer(const grpc::ByteBuffer& buffer) {
  grpc::Slice slice;
  if (!buffer.DumpToSingleSlice(&slice).ok()) return {};
  return std::string(reinterpret_cast<const char*>(slice.begin()), slice.size());
}

// Waits for the next completion on `queue` and checks that it is `tag`.
bool Await(grpc::CompletionQueue& queue, void* tag) {
  void* got = nullptr;
  bool ok = false;
  return queue.Next(&got, &ok) && got == tag && ok;
}

}  // namespace

grpc::Status RawUnaryCall(const std::shared_ptr<grpc::Channel>& channel, const std::string& method,
                          const std::string& request_bytes, std::string* response_bytes) {
  grpc::GenericStub stub(channel);
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
  grpc::CompletionQueue queue;
  const grpc::ByteBuffer request = ToBuffer(request_bytes);
  auto call = stub.PrepareUnaryCall(&context, method, request, &queue);
  call->StartCall();
  grpc::ByteBuffer response;
  grpc::Status status;
  int tag = 1;
  call->Finish(&response, &status, &tag);
  if (!Await(queue, &tag)) status = grpc::Status(grpc::StatusCode::INTERNAL, "completion queue failed");
  *response_bytes = FromBuffer(response);
  queue.Shutdown();
  void* ignored_tag;
  bool ignored_ok;
  while (queue.Next(&ignored_tag, &ignored_ok)) {
  }
  return status;
}

grpc::Status RawStreamOneMessage(const std::shared_ptr<grpc::Channel>& channel, const std::string& method,
                                 const std::string& request_bytes, std::string* response_bytes) {
  std::vector<std::string> responses;
  const grpc::Status status = RawStreamMessages(channel, method, {request_bytes}, &responses);
  if (!responses.empty()) *response_bytes = responses.front();
  return status;
}

grpc::Status RawStreamMessages(const std::shared_ptr<grpc::Channel>& channel, const std::string& method,
                               const std::vector<std::string>& requests, std::vector<std::string>* responses,
                               const std::string& token) {
  grpc::GenericStub stub(channel);
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
  if (!token.empty()) context.AddMetadata("authorization", "Bearer " + token);
  grpc::CompletionQueue queue;
  auto call = stub.PrepareCall(&context, method, &queue);
  int start_tag = 1, write_tag = 2, done_tag = 3, read_tag = 4, finish_tag = 5;
  grpc::Status status(grpc::StatusCode::INTERNAL, "stream failed before finishing");
  call->StartCall(&start_tag);
  if (Await(queue, &start_tag)) {
    bool open = true;
    for (const std::string& bytes : requests) {
      call->Write(ToBuffer(bytes), &write_tag);
      if (!Await(queue, &write_tag)) {
        open = false;
        break;
      }
      grpc::ByteBuffer response;
      call->Read(&response, &read_tag);
      if (!Await(queue, &read_tag)) {
        open = false;
        break;
      }
      responses->push_back(FromBuffer(response));
    }
    if (open) {
      call->WritesDone(&done_tag);
      Await(queue, &done_tag);
    }
  }
  call->Finish(&status, &finish_tag);
  Await(queue, &finish_tag);
  queue.Shutdown();
  void* ignored_tag;
  bool ignored_ok;
  while (queue.Next(&ignored_tag, &ignored_ok)) {
  }
  return status;
}

}  // namespace sam::testing
