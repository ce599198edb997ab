# The ICMP planner (the paper's §3) and its stages. NLopt and yaml-cpp stay in its .cpp files.
turnlab_module(planner_icmp PUBLIC_DEPS turnlab_planner PRIVATE_DEPS NLopt::nlopt yaml-cpp)

# The shipped conflict-point models, assets/models/{leading,following}.yaml, compiled in
# (DefaultConflictModels), so the binary needs no asset folder at run time.
turnlab_embed_files(turnlab_planner_icmp planner/icmp/embedded_models_data.inc
                    ${TURNLAB_ASSETS_DIR}/models/leading.yaml
                    ${TURNLAB_ASSETS_DIR}/models/following.yaml)
