# Thin: unpack snakemake, call pilesim; a failure's traceback goes into the job's log.
from pilesim import pipeline

with pipeline.logged(snakemake.log[0]):
    p, o = snakemake.params, snakemake.output
    pipeline.fig1_pile(
        banks=list(snakemake.input.banks),
        pile_id=p.pile_id,
        candidates=p.candidates,
        widths=p.widths,
        outcomes=p.outcomes,
        physics=p.physics,
        protocol=p.protocol,
        out=o.choice,
        grain_outs=list(o.grains),
        contact_outs=list(o.contacts),
    )
