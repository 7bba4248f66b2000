# The image the Kubernetes Jobs run: the cherenkov binary and the shard and merge scripts.
# Build from the repository root:  docker build -f deploy/Dockerfile -t cherenkov:latest .
FROM rust:1-bookworm AS build
WORKDIR /src
COPY . .
RUN cargo build --release -p cherenkov

FROM debian:bookworm-slim
COPY --from=build /src/target/release/cherenkov /usr/local/bin/cherenkov
COPY deploy/shard.sh deploy/merge.sh /opt/cherenkov/deploy/
RUN chmod +x /opt/cherenkov/deploy/*.sh
ENTRYPOINT ["cherenkov"]
