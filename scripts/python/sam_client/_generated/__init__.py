"""The sam.v1 messages and gRPC stubs generated from proto/sam/v1/environment.proto.

An installed package carries them here (setup.py generates them at build time); in a source
checkout sam_client._proto generates them into a cache folder and adds it to this package's
__path__. Import them through sam_client (sam_client.pb, sam_client.pb_grpc), not from here.
"""
