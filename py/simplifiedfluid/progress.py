"""Where a long script is: one line per finished stage on stderr, with the time spent and an
estimate of the time left from the stages done so far. The same line whether or not stderr is a
terminal, so that a log (yade-batch, CI) reads as well as a shell."""
import sys
import time

__all__ = ['Progress']


class Progress:
    """total stages of `what`; done(stage) after each one. weights (optional, one per stage) make
    the estimate count the stages left by their expected cost, e.g. their particle-steps."""

    def __init__(self, what, total, weights=None, stream=None):
        if weights is not None and len(weights) != total:
            raise ValueError(f"Progress: {len(weights)} weights for {total} stages")
        self.what, self.total, self.count = what, total, 0
        self.weights = list(weights) if weights is not None else [1.0] * total
        self.stream = stream if stream is not None else sys.stderr
        self.start = time.perf_counter()

    def done(self, stage=''):
        self.count += 1
        elapsed = time.perf_counter() - self.start
        doneWeight, leftWeight = sum(self.weights[:self.count]), sum(self.weights[self.count:])
        left = elapsed * leftWeight / doneWeight if doneWeight > 0 else float('nan')
        tail = f", about {_duration(left)} left" if self.count < self.total else ''
        label = f": {stage}" if stage else ''
        print(f"[{self.what} {self.count}/{self.total}]{label} ({_duration(elapsed)} so far{tail})", file=self.stream, flush=True)


def _duration(seconds):
    if seconds != seconds:  # NaN: nothing to estimate from
        return '?'
    return f"{seconds:.0f} s" if seconds < 120 else f"{seconds / 60:.1f} min"
