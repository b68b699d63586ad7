"""A reinforcement-learning-style loop over twin.Env with image observations: episodes
of a behaviour policy (the scene's LQR gain on the newest measurement, with Gaussian
exploration), each step's frame, action and reward kept in a replay buffer.

    PYTHONPATH=build/python python3 engine/python/examples/env_rollouts.py [EPISODES] [DURATION_S]
"""

import sys

import numpy as np

import twin


def reward(obs, action, info):
    alpha_m, theta_rad = info["x_true"][:2]
    return -(theta_rad ** 2 + 0.1 * alpha_m ** 2)


def main():
    episodes = int(sys.argv[1]) if len(sys.argv) > 1 else 3
    duration_s = float(sys.argv[2]) if len(sys.argv) > 2 else 2.0
    scene = twin.load_scene("scenes/bench_nipvss.yaml", set={"simulation.duration_s": duration_s})
    env = twin.Env(scene, observe="both", reward=reward)
    K = scene.design()["K_lqr"]
    rng = np.random.default_rng(0)
    frames, actions, rewards = [], [], []
    for episode in range(episodes):
        (x, image), info = env.reset(seed=episode + 1)
        ret, steps, done = 0.0, 0, False
        while not done:
            u = np.zeros(1) if np.isnan(x).any() else K @ x + rng.normal(0.0, 0.2, 1)
            (x, image), r, terminated, truncated, info = env.step(u)
            frames.append(image[::4, ::4].copy())  # a quarter of the resolution, as a learner might keep
            actions.append(u)
            rewards.append(r)
            ret += r
            steps += 1
            done = terminated or truncated
        print(f"episode {episode}: {steps} steps, return {ret:.4f}, status {info['status']}")
    print(f"replay buffer: {len(frames)} frames of {frames[0].shape}, actions {np.array(actions).shape}")
    env.close()


if __name__ == "__main__":
    main()
