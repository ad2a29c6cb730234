"""The reasoner: caption + attention summary + θ_env → hazard a_t, factors θ_t = (d, τ, φ), ρ and m_t."""
