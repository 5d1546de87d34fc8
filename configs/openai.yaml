# The paper's exact setup: Llama-3.1-8B-Instruct for landmarks (here behind vLLM), SigLIP for
# retrieval (precomputed with tools/siglip_embeddings/make_siglip_embeddings.py), GPT-4o for
# grounding (Approach I) and path rating (Approach II).
#   export OPENAI_API_KEY=...            # read from the variable named below, never logged
#   vllm serve meta-llama/Llama-3.1-8B-Instruct --port 8000
#   travel run --config configs/openai.yaml --scans <the five scans>
# Switch method.ranking to `rating` for Approach II. OpenAI rate limits answer 429 with
# Retry-After, which the client honours; keep max_concurrency within your tier's limits.
data_root: ../shared/data
split: val_seen
map: train_trajectories    # the paper's map: the viewpoints of the scan's R2R train paths

method:
  top_k: 3
  repeats: 3
  seed: 0
  success_ndtw: 0.87
  ranking: alignment
  hypotheses: top_k       # the paper's one hypothesis per retrieved goal

backends:
  landmarks:
    kind: llm
    base_url: http://127.0.0.1:8000/v1
    model: meta-llama/Llama-3.1-8B-Instruct
    temperature: 0
    max_tokens: 128
  retrieval:
    kind: embedding
    node_embeddings: data/siglip/nodes
    text_embeddings: data/siglip/texts.npy
    text_template: "a photo of a {landmark}"
  grounding:
    kind: vlm
    base_url: https://api.openai.com/v1
    model: gpt-4o
    api_key_env: OPENAI_API_KEY
    temperature: 0
    max_tokens: 64
    timeout_s: 120
    max_concurrency: 8
    pricing: {input_per_mtok: 2.50, output_per_mtok: 10.00}   # USD per million tokens (gpt-4o list price; check yours)
    retries: 6
    backoff_initial_ms: 1000
    backoff_max_ms: 60000
    image_root: data/panoramas
    image_layout: equirectangular
    image_max_side: 1024
  rating:
    kind: vlm
    base_url: https://api.openai.com/v1
    model: gpt-4o
    api_key_env: OPENAI_API_KEY
    temperature: 0
    max_tokens: 16
    timeout_s: 180
    max_concurrency: 4
    retries: 6
    backoff_initial_ms: 1000
    backoff_max_ms: 60000
    image_root: data/panoramas
    image_max_side: 512
  captioning:             # travel caption: each map node described once (README "Caption once")
    kind: vlm
    base_url: https://api.openai.com/v1
    model: gpt-4o
    api_key_env: OPENAI_API_KEY
    temperature: 0
    max_tokens: 400         # 8 one-sentence captions
    timeout_s: 120
    max_concurrency: 8
    pricing: {input_per_mtok: 2.50, output_per_mtok: 10.00}
    retries: 6
    backoff_initial_ms: 1000
    backoff_max_ms: 60000
    image_root: data/panoramas
    image_layout: equirectangular
    crops_per_request: 8    # the 8 heading sectors of one elevation: 3 requests a viewpoint
