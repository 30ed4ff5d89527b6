# The farm: job directories, the frame scheduler, worker processes, records, assembly into video, Slurm.
bulbfarm_layer(bulbfarm_farm DIR farm LAYERS bulbfarm_timeline bulbfarm_image PRIVATE_LIBS Threads::Threads)
