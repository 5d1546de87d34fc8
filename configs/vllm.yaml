# Every model behind vLLM's OpenAI-compatible server, and SigLIP text embeddings from an
# infinity server:
#   vllm serve meta-llama/Llama-3.1-8B-Instruct --port 8000
#   vllm serve Qwen/Qwen2-VL-7B-Instruct --port 8001 --limit-mm-per-prompt image=16
#   infinity_emb v2 --model-id google/siglip-so400m-patch14-384 --port 7997
# Node embeddings and panoramas come from disk: see tools/siglip_embeddings/. Replies are
# cached in <cache dir>/model-replies.sqlite (set `cache: none` to switch that off).
data_root: ../shared/data
split: val_seen
map: connectivity          # or train_trajectories (the paper's map)

method:
  top_k: 3
  repeats: 3
  seed: 0
  success_ndtw: 0.87
  ranking: alignment       # Approach I; `rating` is Approach II (backends.rating)
  hypotheses: top_k       # the paper's one hypothesis per retrieved goal

backends:
  landmarks:
    kind: llm
    base_url: http://127.0.0.1:8000/v1
    model: meta-llama/Llama-3.1-8B-Instruct
    temperature: 0
    max_tokens: 128
    timeout_s: 60
    max_concurrency: 16
  retrieval:
    kind: embedding
    node_embeddings: data/siglip/nodes         # <scan>.npy + <scan>.ids.txt
    base_url: http://127.0.0.1:7997            # infinity serves /embeddings at the root
    model: google/siglip-so400m-patch14-384
    modality: text
    text_template: "a photo of a {landmark}"
  grounding:
    kind: vlm
    base_url: http://127.0.0.1:8001/v1
    model: Qwen/Qwen2-VL-7B-Instruct
    temperature: 0
    max_tokens: 64
    timeout_s: 120
    max_concurrency: 8
    image_root: data/panoramas                 # <scan>/<viewpoint>.jpg
    image_layout: equirectangular              # or skybox (matterport_skybox_images/)
    image_max_side: 1024
  rating:
    kind: vlm
    base_url: http://127.0.0.1:8001/v1
    model: Qwen/Qwen2-VL-7B-Instruct
    temperature: 0
    max_tokens: 16
    timeout_s: 180
    max_concurrency: 4
    image_root: data/panoramas
    image_max_side: 512
  captioning:             # travel caption: each map node described once (README "Caption once")
    kind: vlm
    base_url: http://127.0.0.1:8001/v1
    model: Qwen/Qwen2-VL-7B-Instruct
    temperature: 0
    max_tokens: 400
    timeout_s: 180
    max_concurrency: 8
    image_root: data/panoramas
    image_layout: equirectangular
    crops_per_request: 8    # within --limit-mm-per-prompt image=16
