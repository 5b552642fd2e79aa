# Project tools (model bundler, benchmarks).
