# Sourced by the bench scripts: the committed decisive-campaign state they continue, (0.9, 0.9,
# seed 1) (its final state: the compact copy no longer holds it), and how they continue it.
campaign_point=docs/results/campaigns/decisive/Yb_Ym_s12/yield_bulk0.9_yield_band0.9_seed1
campaign_state=bench/states/decisive_0.9_0.9_seed1.config

# continue_campaign_state DEM2D OUT_DIR [dem2d run options...]: the point from that state, quiet,
# without the LAMMPS data file
continue_campaign_state() {
    local dem2d=$1 out=$2
    shift 2
    "$dem2d" run "$campaign_point/point.toml" --set scene.initial_configuration="$campaign_state" \
        --set output.lammps_data=false --out "$out" -q "$@"
}
