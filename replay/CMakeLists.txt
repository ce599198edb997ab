# replay/: a run log (in memory, or read back by logs/run_folder.h) as the renderer's frame scenes.
turnlab_module(replay PUBLIC_DEPS turnlab_sim turnlab_render turnlab_world)
