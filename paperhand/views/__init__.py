"""Ways to see a run: live terminal tree, HTML replay, plots, video, BehaviorTree.CPP XML."""
