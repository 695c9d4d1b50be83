"""The encoder's module exercise (notebook 02): right encoders written three ways pass, each slip fails naming where."""

import pytest
import torch

from spsm.course import EncoderScaffold, check, exercises
from spsm.course.checks.answers import MyEncoder


class ScatterEncoder(MyEncoder):  # sums by scatter_add and a masked readout by torch.where
    def aggregate(self, messages, edges, num_nodes):
        index = edges[0][:, None].expand(-1, messages.shape[1])
        return messages.new_zeros(num_nodes, messages.shape[1]).scatter_add(0, index, messages)

    def readout(self, z, graph, num_graphs, mask=None):
        if mask is not None:
            z = torch.where(mask[:, None], z, torch.zeros_like(z))
        index = graph[:, None].expand(-1, z.shape[1])
        return z.new_zeros(num_graphs, z.shape[1]).scatter_add(0, index, z)


class OneHotEncoder(EncoderScaffold):  # every sum a product with a one-hot matrix, the rounds unrolled by pairs
    def message(self, t, h, h0, edges):
        receivers, senders = edges[0], edges[1]
        return self.f_msg[t](torch.cat([h.index_select(0, receivers), h[senders], h0[receivers], h0[senders]], 1))

    def aggregate(self, messages, edges, num_nodes):
        onehot = torch.zeros(num_nodes, messages.shape[0], dtype=messages.dtype)
        onehot[edges[0], torch.arange(messages.shape[0])] = 1
        return onehot @ messages

    def update(self, t, h, m, h0):
        return self.norm[t](self.f_update[t](torch.cat((h, m, h0), dim=-1)))

    def gated(self, k, h):
        return torch.sigmoid(self.f_gate[k](h)) * self.f_project[k](h)

    def readout(self, z, graph, num_graphs, mask=None):
        onehot = torch.nn.functional.one_hot(graph, num_graphs).to(z.dtype).T
        if mask is not None:
            onehot = onehot * mask.to(z.dtype)[None, :]
        return onehot @ z

    def forward(self, batch, subset=None):
        h0 = self.f_init(batch.x)
        states, h = [h0], h0
        for pair in range(self.rounds // 2):
            for t, edges in ((2 * pair, batch.part_edges), (2 * pair + 1, batch.contact_edges)):
                h = self.update(t, h, self.aggregate(self.message(t, h, h0, edges), edges, batch.num_nodes), h0)
            states.append(h)
        graph_of = lambda mask: self.f_graph(  # noqa: E731
            torch.cat(
                [self.readout(self.gated(k, s), batch.graph, batch.num_graphs, mask) for k, s in enumerate(states)], 1
            )
        )
        return self.f_node(torch.cat(states, 1)), graph_of(None), None if subset is None else graph_of(subset)


def _slip(**methods):
    return type("Slip", (MyEncoder,), methods)


SLIPS = {
    "update without its LayerNorm": (
        _slip(update=lambda self, t, h, m, h0: self.f_update[t](torch.cat([h, m, h0], 1))),
        "(update) differs",
    ),
    "message reads sender first": (
        _slip(message=lambda self, t, h, h0, e: self.f_msg[t](torch.cat([h[e[1]], h[e[0]], h0[e[1]], h0[e[0]]], 1))),
        "(message) over the part edges",
    ),
    "message without h0": (
        _slip(message=lambda self, t, h, h0, e: self.f_msg[t](torch.cat([h[e[0]], h[e[1]], h[e[0]], h[e[1]]], 1))),
        "(message) over the contact edges (round 2), after round 1",
    ),
    "messages summed at the senders": (
        _slip(aggregate=lambda self, m, e, n: torch.zeros(n, m.shape[1]).index_add(0, e[1], m)),
        "(aggregate) differs",
    ),
    "the mean instead of the sum": (
        _slip(
            aggregate=lambda self, m, e, n: (
                torch.zeros(n, m.shape[1]).index_add(0, e[0], m)
                / torch.bincount(e[0], minlength=n).clamp_min(1)[:, None]
            )
        ),
        "(aggregate) differs",
    ),
    "gate without its sigmoid": (
        _slip(gated=lambda self, k, h: self.f_project[k](h) * self.f_gate[k](h)),
        "(gated) differs",
    ),
    "the mask ignored": (
        _slip(readout=lambda self, z, g, n, mask=None: MyEncoder.readout(self, z, g, n)),
        "(readout with a mask)",
    ),
}


def _swapped_edges(self, batch, subset=None):  # contact edges in the odd rounds: the rounds' kinds swapped
    swapped = type(batch)(batch.x, batch.contact_edges, batch.part_edges, batch.graph, batch.num_graphs)
    return MyEncoder.forward(self, swapped, subset)


def _every_round(self, batch, subset=None):  # f_node over every round's state would not even fit f_node
    h0 = self.f_init(batch.x)
    kept, h = [h0], h0
    for t in range(self.rounds):
        edges = batch.part_edges if t % 2 == 0 else batch.contact_edges
        h = self.update(t, h, self.aggregate(self.message(t, h, h0, edges), edges, batch.num_nodes), h0)
    kept += [h] * (self.rounds // 2)  # the last state repeated instead of every second one
    nodes = self.f_node(torch.cat(kept, 1))
    g = self.f_graph(
        torch.cat([self.readout(self.gated(k, x), batch.graph, batch.num_graphs) for k, x in enumerate(kept)], 1)
    )
    return nodes, g, None


SLIPS["the rounds' edge kinds swapped"] = (_slip(forward=_swapped_edges), "forward's node features")
SLIPS["only the last state read out"] = (_slip(forward=_every_round), "forward's node features")
SLIPS["a gate detached"] = (
    _slip(gated=lambda self, k, h: self.f_project[k](h) * torch.sigmoid(self.f_gate[k](h)).detach()),
    "gradient",
)


@pytest.mark.parametrize("right", [MyEncoder, ScatterEncoder, OneHotEncoder], ids=lambda c: c.__name__)
def test_right_encoders_pass(capsys, right):
    assert check("encoder-module", right) is True, capsys.readouterr().out


@pytest.mark.parametrize("slip", list(SLIPS), ids=list(SLIPS))
def test_each_slip_fails_naming_where(capsys, slip):
    answer, says = SLIPS[slip]
    assert check("encoder-module", answer) is False
    out = capsys.readouterr().out
    assert out.startswith("encoder-module — ") and says in out, out


def test_an_unwritten_method_is_named(capsys):
    class Partial(EncoderScaffold):
        def message(self, t, h, h0, edges):
            return MyEncoder.message(self, t, h, h0, edges)

    assert check("encoder-module", Partial) is False
    assert "does not write aggregate" in capsys.readouterr().out


def test_the_encoder_exercise_is_listed_in_02():
    assert ("encoder-module", "02", "module") in {(e.id, e.notebook, e.scope) for e in exercises()}
