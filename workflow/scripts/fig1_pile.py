# Thin: unpack snakemake, call pilesim; a failure's traceback goes into the job's log.
from pilesim import pipeline

with pipeline.logged(snakemake.log[0]):
    p, o = snakemake.params, snakemake.output
    pipeline.fig1_pile(
        list(snakemake.input.banks),
        p.pile_id,
        p.candidates,
        p.widths,
        p.outcomes,
        p.physics,
        p.protocol,
        o.choice,
        list(o.grains),
        list(o.contacts),
    )
