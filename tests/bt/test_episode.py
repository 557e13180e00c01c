"""bt.play: the generic episode loop, on an env that knows nothing of trees."""

from __future__ import annotations

import gymnasium as gym

import bt


class Push:
    """Pushes the cart toward the pole's lean; counts resets."""

    resets = 0

    def reset(self) -> None:
        self.resets += 1

    def __call__(self, obs):
        return int(obs[2] > 0)


def test_play_returns_the_episode_record():
    env, policy = gym.make("CartPole-v1"), Push()
    episode = bt.play(env, policy, seed=3)
    assert policy.resets == 1
    assert episode.seed == 3 and episode.steps == episode.total_return  # reward 1 per step
    assert episode.terminated != episode.truncated
    again = bt.play(env, policy, seed=3)
    assert again == episode and policy.resets == 2


def test_max_steps_truncates():
    episode = bt.play(gym.make("CartPole-v1"), Push(), seed=0, max_steps=7)
    assert (episode.steps, episode.truncated, episode.terminated) == (7, True, False)
