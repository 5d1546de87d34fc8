# Every model behind Ollama's OpenAI-compatible endpoint (/v1):
#   ollama pull llama3.1:8b && ollama pull llama3.2-vision:11b && ollama serve
# Ollama serves no SigLIP, so the landmark texts' embeddings come from a precomputed table
# (tools/siglip_embeddings/make_siglip_embeddings.py --texts). Ollama answers one request per
# model at a time unless OLLAMA_NUM_PARALLEL is raised; max_concurrency matches that.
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
    base_url: http://127.0.0.1:11434/v1
    model: llama3.1:8b
    temperature: 0
    max_tokens: 128
    timeout_s: 120
    max_concurrency: 2
  retrieval:
    kind: embedding
    node_embeddings: data/siglip/nodes
    text_embeddings: data/siglip/texts.npy     # + texts.ids.txt, one landmark text a line
    text_template: "a photo of a {landmark}"
  grounding:
    kind: vlm
    base_url: http://127.0.0.1:11434/v1
    model: llama3.2-vision:11b
    temperature: 0
    max_tokens: 64
    timeout_s: 300
    max_concurrency: 2
    image_root: data/panoramas
    image_layout: equirectangular
    image_max_side: 768
  rating:
    kind: vlm
    base_url: http://127.0.0.1:11434/v1
    model: llama3.2-vision:11b
    temperature: 0
    max_tokens: 16
    timeout_s: 600
    max_concurrency: 1
    image_root: data/panoramas
    image_max_side: 512
  captioning:             # travel caption: each map node described once (README "Caption once")
    kind: vlm
    base_url: http://127.0.0.1:11434/v1
    model: llama3.2-vision:11b
    temperature: 0
    max_tokens: 60
    timeout_s: 300
    max_concurrency: 2
    image_root: data/panoramas
    image_layout: equirectangular
    crops_per_request: 1    # llama3.2-vision takes one image a request: 24 requests a viewpoint, free-text replies
