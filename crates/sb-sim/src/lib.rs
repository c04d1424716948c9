//! Hybrid simulator of the perching robot (arriving with issue 5).
