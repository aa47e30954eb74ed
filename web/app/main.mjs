// Page entry (shell; the walk view and the panel land with the foundation's page work).
import { loadCore } from '../../wasm/js/core.mjs';

const core = await loadCore();
document.getElementById('viewport').textContent = `Rigless core loaded: samples ${core.sampleNames().join(', ')}`;
document.body.dataset.state = 'ready';
