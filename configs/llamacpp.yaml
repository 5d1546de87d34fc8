# llama.cpp's llama-server (OpenAI-compatible under /v1), one server per model:
#   llama-server -m Llama-3.1-8B-Instruct-Q4_K_M.gguf --port 8080 -np 4
#   llama-server -m Qwen2-VL-7B-Instruct-Q4_K_M.gguf --mmproj mmproj-Qwen2-VL-7B.gguf --port 8081 -np 4
# llama-server ignores the model name; it is kept for the reply cache's key.
data_root: ../shared/data
split: val_seen
map: connectivity

method:
  top_k: 3
  repeats: 3
  ranking: alignment
  hypotheses: top_k       # the paper's one hypothesis per retrieved goal

backends:
  landmarks:
    kind: llm
    base_url: http://127.0.0.1:8080/v1
    model: llama-3.1-8b-instruct-q4_k_m
    temperature: 0
    max_tokens: 128
    timeout_s: 120
    max_concurrency: 4       # = the server's -np slots
    keep_alive: false       # cpp-httplib (llama-server is built on it) leaves Nagle on by default: kept connections waited ~40 ms a reply (BENCHMARKS.md)
  retrieval:
    kind: embedding
    node_embeddings: data/siglip/nodes
    text_embeddings: data/siglip/texts.npy
    text_template: "a photo of a {landmark}"
  grounding:
    kind: vlm
    base_url: http://127.0.0.1:8081/v1
    model: qwen2-vl-7b-instruct-q4_k_m
    temperature: 0
    max_tokens: 64
    timeout_s: 300
    max_concurrency: 4
    keep_alive: false       # cpp-httplib (llama-server is built on it) leaves Nagle on by default: kept connections waited ~40 ms a reply (BENCHMARKS.md)
    image_root: data/panoramas
    image_layout: equirectangular
    image_max_side: 768
  rating:
    kind: vlm
    base_url: http://127.0.0.1:8081/v1
    model: qwen2-vl-7b-instruct-q4_k_m
    temperature: 0
    max_tokens: 16
    timeout_s: 600
    max_concurrency: 2
    keep_alive: false       # cpp-httplib (llama-server is built on it) leaves Nagle on by default: kept connections waited ~40 ms a reply (BENCHMARKS.md)
    image_root: data/panoramas
    image_max_side: 512
  captioning:             # travel caption: each map node described once (README "Caption once")
    kind: vlm
    base_url: http://127.0.0.1:8081/v1
    model: qwen2-vl-7b-instruct-q4_k_m
    temperature: 0
    max_tokens: 60
    timeout_s: 300
    max_concurrency: 4
    keep_alive: false
    image_root: data/panoramas
    image_layout: equirectangular
    crops_per_request: 1    # one image a request, the safe choice for llama-server's multimodal path
